# Helpers shared by every folder: one static library per folder (folder = target = namespace).

set(OMNILRF_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wnull-dereference
    # Designated initializers (Options{.field = v}) leave the other fields at their defaults on
    # purpose; GCC 12 would warn about each of them.
    -Wno-missing-field-initializers)
# GCC 12 reports false -Wrestrict positives inside std::string concatenation at -O2/-O3
# (GCC bug 105329); the warning is off until the compiler is fixed.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND OMNILRF_WARNINGS -Wno-restrict)
endif()
if(OMNILRF_WERROR)
  list(APPEND OMNILRF_WARNINGS -Werror)
endif()

# Compile options for code we own (not for third-party headers, which are SYSTEM includes).
function(omnilrf_target_warnings target)
  target_compile_options(${target} PRIVATE ${OMNILRF_WARNINGS})
endfunction()

# With OMNILRF_UNITY_BUILD, compiles `target` as unity batches of 8 files. For the glue folders
# only: the algorithm folders (models, solvers, calibration) keep one object per file, since their
# files are heavy on their own, carry per-file ISA flags (solvers' kernels) and are where a change
# should rebuild one file. Measured on four CLI commands under ASan + UBSan at -O1: 113 s of CPU
# as four objects, 45 s as one batch (GCC 12, 2-core AMD EPYC).
function(omnilrf_unity target)
  if(OMNILRF_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# omnilrf_add_library(<name> [SOURCES ...] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Builds static library omnilrf_<name>, alias omnilrf::<name>, exported as omnilrf::<name>.
# Without SOURCES, every *.cc of the folder is compiled (a new file needs no CMake edit).
# Headers are included from the repository root: #include "models/core/pose2.h".
function(omnilrf_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    file(GLOB ARG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  endif()
  if(NOT ARG_SOURCES)
    message(STATUS "omnilrf: library ${name} has no sources yet; skipped")
    return()
  endif()
  set(target omnilrf_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(omnilrf::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
      $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/omnilrf>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  omnilrf_target_warnings(${target})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  if(rel MATCHES "^experiments/")
    omnilrf_unity(${target})
  endif()
  file(GLOB headers ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/omnilrf/${rel})
  install(TARGETS ${target} EXPORT omnilrfTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# omnilrf_add_test(<name> [SOURCES ...] DEPS ... [LABELS ...] [COST seconds] [TIMEOUT seconds])
# One GoogleTest executable per folder; every test case gets the given CTest labels.
# Without SOURCES, every *_test.cc of the folder is compiled. COST (CTest's property: a parallel
# run starts the costliest tests first until it has measured them) for an executable whose test
# cases are the run's long pole, so they do not start last on a fresh clone. TIMEOUT (CTest's
# property, which the presets' default timeout does not override) for test cases whose time a
# loaded machine can stretch past that default.
function(omnilrf_add_test name)
  cmake_parse_arguments(ARG "" "COST;TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_SOURCES)
    file(GLOB ARG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  endif()
  if(NOT ARG_SOURCES)
    message(STATUS "omnilrf: ${name} has no *_test.cc yet; skipped")
    return()
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  omnilrf_target_warnings(${name})
  omnilrf_unity(${name})
  # Without the program (OMNILRF_BUILD_PROGRAM off) OMNILRF_BINARY is empty and the tests that
  # run it skip (tests/support/test_support.h, OMNILRF_REQUIRE_PROGRAM).
  set(binary "")
  if(OMNILRF_BUILD_PROGRAM)
    set(binary "$<TARGET_FILE:omnilrf>")
  endif()
  target_compile_definitions(${name} PRIVATE
      OMNILRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      OMNILRF_BINARY="${binary}")
  include(GoogleTest)
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  set(timeout)
  if(ARG_TIMEOUT)
    set(timeout TIMEOUT ${ARG_TIMEOUT})
  endif()
  gtest_discover_tests(${name}
      PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT "OMNILRF_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp"
      COST ${ARG_COST} ${timeout}
      DISCOVERY_TIMEOUT 60)
endfunction()

# Installs the CMake package so that find_package(omnilrf) works after cmake --install.
function(omnilrf_install_package)
  include(CMakePackageConfigHelpers)
  # The peer libraries (solvers/peers) whose adapters are compiled into omnilrf_solvers.
  get_property(peer_dependencies GLOBAL PROPERTY OMNILRF_PEER_DEPENDENCIES)
  string(REPLACE ";" "\n" OMNILRF_PEER_DEPENDENCIES "${peer_dependencies}")
  install(EXPORT omnilrfTargets NAMESPACE omnilrf:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnilrf)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/omnilrfConfig.cmake.in
      ${PROJECT_BINARY_DIR}/omnilrfConfig.cmake
      INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnilrf)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/omnilrfConfigVersion.cmake
      COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/omnilrfConfig.cmake ${PROJECT_BINARY_DIR}/omnilrfConfigVersion.cmake
      DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/omnilrf)
endfunction()
