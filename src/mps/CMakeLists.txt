# The solver library: every module of src/mps, one target. Dependencies point one way:
# core -> neighbors -> operators -> {pressure, boundary, bodies, sensors} -> time -> cases -> io.
set(build_info_cpp "${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp")
add_custom_target(mps_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${build_info_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${build_info_cpp}
  COMMENT "Recording the git commit")

add_library(mps_lib STATIC
  pressure/conjugate_gradient.cpp
  pressure/linear_solver.cpp
  time/semi_implicit_step.cpp
  time/run_loop.cpp
  time/run_monitor.cpp
  sensors/time_series.cpp
  cases/geometry.cpp
  cases/geometry_3d.cpp
  cases/wall_motion_check.cpp
  io/atomic_file.cpp
  io/case_reader.cpp
  io/checkpoint_file.cpp
  io/read_bodies.cpp
  io/read_geometry.cpp
  io/read_sensors.cpp
  io/series_file.cpp
  io/run_output.cpp
  io/vtu_writer.cpp
  ${build_info_cpp})
add_dependencies(mps_lib mps_build_info)
target_include_directories(mps_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mps_lib
  PUBLIC mps_options Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
