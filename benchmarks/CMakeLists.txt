# Google Benchmark suite of the hot stages. Each is also a ctest smoke test (smallest size, a few iterations), so
# that the benchmarks never stop compiling or running.
add_executable(mps_benchmarks mps_benchmarks.cpp)
target_link_libraries(mps_benchmarks PRIVATE mps_lib benchmark::benchmark)
if(MPS_BUILD_TESTS)
  foreach(bench neighbor_search number_density viscosity_laplacian pressure_gradient ppe_assembly ppe_solve
                ppe_product memory_bandwidth)
    add_test(NAME benchmark.${bench}
             COMMAND mps_benchmarks "--benchmark_filter=^${bench}/1000($|/)" --benchmark_min_time=0.001)
    set_tests_properties(benchmark.${bench} PROPERTIES LABELS "unit;benchmark")
  endforeach()
endif()
