# The Python module, imported the way a user does (PYTHONPATH = the folder of omnilrf*.so).
find_package(Python3 COMPONENTS Interpreter)
if(NOT TARGET omnilrf_python OR NOT Python3_FOUND)
  return()
endif()
add_test(NAME python_module
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/omnilrf_module_test.py)
set_tests_properties(python_module PROPERTIES LABELS unit
    ENVIRONMENT "PYTHONPATH=${OMNILRF_PYTHON_MODULE_DIR};OMNILRF_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp"
    SKIP_RETURN_CODE 77)
add_test(NAME python_compare_solvers_example
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_solvers_test.py)
set_tests_properties(python_compare_solvers_example PROPERTIES LABELS real-data
    ENVIRONMENT "PYTHONPATH=${OMNILRF_PYTHON_MODULE_DIR};OMNILRF_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp;OMNILRF_BINARY=$<TARGET_FILE:omnilrf>"
    SKIP_RETURN_CODE 77)
