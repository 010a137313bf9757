# The docs are generated, not typed: the committed generated parts match the freshly built
# program (docs_fresh), and no hand-written page holds a typed measured number
# (docs_no_typed_numbers). Both are cheap (a few `omnilrf --help` runs and a text scan).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME docs_fresh
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_fresh.py
                 --omnilrf $<TARGET_FILE:omnilrf> --source ${PROJECT_SOURCE_DIR})
add_test(NAME docs_no_typed_numbers
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-doc-numbers.py)
set_tests_properties(docs_fresh docs_no_typed_numbers PROPERTIES LABELS unit)
# The committed docs list the peer adapters (solvers/peers); a build without one of their
# libraries lists fewer solvers, so its docs cannot match: the test is reported as disabled.
if(NOT (OMNILRF_PEER_PCL AND OMNILRF_PEER_MRPT AND OMNILRF_PEER_OPEN3D))
  set_tests_properties(docs_fresh PROPERTIES DISABLED TRUE)
  message(STATUS "omnilrf: docs_fresh disabled (the docs are generated with PCL, MRPT and Open3D)")
endif()
