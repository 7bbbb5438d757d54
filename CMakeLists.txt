cmake_minimum_required(VERSION 3.25)
project(mps VERSION 0.1.0 DESCRIPTION "Moving Particle Semi-implicit solver for violent free-surface flows" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MPS_NATIVE "Optimise for the CPU of the machine that builds (results then differ in the last bits from machine to machine)" OFF)
option(MPS_SANITIZE "Build with -fsanitize=address,undefined (debug test builds)" OFF)
option(MPS_WERROR "Treat warnings as errors" OFF)
option(MPS_BUILD_TESTS "Build the unit and validation tests" ON)
option(MPS_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# Compile options shared by every target of the project, carried by an interface target (no global definitions).
add_library(mps_options INTERFACE)
target_compile_features(mps_options INTERFACE cxx_std_20)
target_compile_options(mps_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# std::sqrt without the errno check (a compare and a branch per call in every neighbour loop); the results are the
# same bits: the dam break 2.126 -> 2.078 s on 2 threads, faster in 7 of 8 interleaved rounds (docs/performance.md)
target_compile_options(mps_options INTERFACE -fno-math-errno)
# GCC 12 reports false -Wmaybe-uninitialized warnings inside its own AVX-512 intrinsics whenever it inlines Eigen's
# vectorised reductions (GCC bug 105593, fixed in GCC 13); the warning says nothing about our code there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mps_options INTERFACE -Wno-maybe-uninitialized)
endif()
if(MPS_WERROR)
  target_compile_options(mps_options INTERFACE -Werror)
endif()
if(MPS_NATIVE)
  target_compile_options(mps_options INTERFACE -march=native)
endif()
if(MPS_SANITIZE)
  target_compile_options(mps_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(mps_options INTERFACE -fsanitize=address,undefined)
endif()
# Eigen's assertions cost milliseconds per step: keep them out of optimised builds.
target_compile_definitions(mps_options INTERFACE $<$<NOT:$<CONFIG:Debug>>:EIGEN_NO_DEBUG>)

add_subdirectory(src/mps)
add_subdirectory(app)

if(MPS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MPS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
