# The `omnilrf` Python module, built when pybind11 (Debian: pybind11-dev) and the Python
# headers are found; installed into the prefix's Python site folder by cmake --install.
# Not under the sanitizers: an uninstrumented python3 cannot load an ASan-built module.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "omnilrf: sanitizer build; the Python module is not built")
  return()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT pybind11_FOUND)
  message(STATUS "omnilrf: pybind11 not found; the Python module is not built")
  return()
endif()
# NO_EXTRAS: no link-time optimisation (a slow serial link on two cores) and no stripping.
pybind11_add_module(omnilrf_python NO_EXTRAS omnilrf_module.cc)
set_target_properties(omnilrf_python PROPERTIES OUTPUT_NAME omnilrf
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(omnilrf_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(omnilrf_python PRIVATE omnilrf::pipelines omnilrf::metrics omnilrf::io
                      omnilrf::solvers omnilrf::calibration omnilrf::camera)
omnilrf_target_warnings(omnilrf_python)
set(OMNILRF_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the omnilrf Python module, under the prefix")
install(TARGETS omnilrf_python LIBRARY DESTINATION ${OMNILRF_PYTHON_INSTALL_DIR})
set(OMNILRF_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
