add_executable(mps_unit_tests
  core/particle_set_test.cpp
  core/parallel_test.cpp
  core/load_balance_test.cpp
  core/thread_governor_test.cpp
  core/rigid_frame_test.cpp
  bodies/rigid_bodies_test.cpp
  bodies/body_moment_test.cpp
  boundary/collision_test.cpp
  boundary/wall_test.cpp
  boundary/wave_maker_test.cpp
  boundary/damping_zone_test.cpp
  time/run_monitor_test.cpp
  neighbors/neighbors_test.cpp
  operators/operators_test.cpp
  operators/particle_shifting_test.cpp
  pressure/pressure_test.cpp
  pressure/free_surface_test.cpp
  io/case_reader_test.cpp
  io/case_3d_test.cpp
  io/series_file_test.cpp
  io/checkpoint_file_test.cpp
  sensors/time_series_test.cpp)
target_link_libraries(mps_unit_tests PRIVATE mps_lib GTest::gtest_main)
gtest_discover_tests(mps_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
