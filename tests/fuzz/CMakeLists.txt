add_executable(mps_case_fuzz case_reader_fuzz.cpp)
target_link_libraries(mps_case_fuzz PRIVATE mps_lib)
target_link_options(mps_case_fuzz PRIVATE -fsanitize=fuzzer)
