# The Python module, imported the way a user does (PYTHONPATH = the folder of omnilrf*.so).
if(NOT TARGET omnilrf_python)
  return()
endif()
add_test(NAME python_module
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/omnilrf_module_test.py)
set_tests_properties(python_module PROPERTIES LABELS unit
    ENVIRONMENT "PYTHONPATH=${OMNILRF_PYTHON_MODULE_DIR};OMNILRF_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp"
    SKIP_RETURN_CODE 77)
