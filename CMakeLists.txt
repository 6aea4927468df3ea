cmake_minimum_required(VERSION 3.25)
project(runout VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Debris-flow runout from slope cross-sections with a 2D DEM")

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RUNOUT_NATIVE "Tune for this machine's CPU (-march=native)" ON)
option(RUNOUT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RUNOUT_BUILD_TESTS "Build the test suite" ON)
option(RUNOUT_BUILD_BENCH "Build the micro-benchmarks in bench/" ON)
option(RUNOUT_MPI "Build with MPI (Open MPI, if found) for transect batches over ranks" ON)
option(RUNOUT_FUZZ "Build the libFuzzer targets in tests/fuzz/ (clang only; preset 'fuzz')" OFF)
if(RUNOUT_FUZZ AND NOT (CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND RUNOUT_BUILD_TESTS))
  message(FATAL_ERROR "RUNOUT_FUZZ=ON needs clang (libFuzzer) and RUNOUT_BUILD_TESTS=ON; "
                      "use `cmake --preset fuzz`")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

include(CompilerOptions)
include(Dependencies)

add_subdirectory(core)
add_subdirectory(profiles)
add_subdirectory(maps)
add_subdirectory(app)

if(RUNOUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RUNOUT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Generator of the shipped SYNTHETIC Malin site (data/malin-site/); not needed to use it.
add_subdirectory(tools)
