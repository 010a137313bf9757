cmake_minimum_required(VERSION 3.25)
project(omnilrf VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Scan matching, mapping, omnidirectional-camera calibration and pedestrian tracking for indoor robots with a 2D LRF")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(OMNILRF_WERROR "Treat warnings as errors (on in CI)" OFF)
option(OMNILRF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(OMNILRF_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The glue folders (experiments/*, the CLI, the tests) repeat the same heavy headers (CLI11,
# nlohmann-json, OpenCV, GoogleTest) in dozens of small files: compiled as unity batches their
# from-scratch build takes a fraction of the CPU (CI's presets turn it on; see cmake/omnilrf_helpers.cmake).
option(OMNILRF_UNITY_BUILD "Compile the experiments, CLI and test folders as unity batches (CI)" OFF)
# Off: the libraries (models, solvers, calibration, experiments/io, metrics, figures, pipelines)
# and their own tests only — no experiment tables, CLI program, sweeps, Python module or benches,
# and none of the tests that drive the program. The sanitizer preset builds this way (.ci/run).
option(OMNILRF_BUILD_PROGRAM "Build the experiments, the omnilrf program and the tests that run it" ON)
option(OMNILRF_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang; see the fuzz preset)" OFF)

include(GNUInstallDirs)
enable_testing()
include(cmake/omnilrf_helpers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d ccalib)

add_subdirectory(models)
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt 2.7 REQUIRED)
include(cmake/omnilrf_peers.cmake)
add_subdirectory(solvers)
add_subdirectory(calibration)
add_subdirectory(experiments)
if(OMNILRF_BUILD_BENCH AND OMNILRF_BUILD_PROGRAM)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(OMNILRF_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(OMNILRF_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

omnilrf_install_package()
