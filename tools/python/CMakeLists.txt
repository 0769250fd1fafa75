# The Python module `radarcal` (pybind11, Debian's pybind11-dev), built when
# pybind11 is found, into build/python/ (the tests and the notebook import it
# from there) and installed into lib/python3/dist-packages. Debian's
# /usr/bin/python3 is the interpreter: the python3 first on PATH may be
# another one, without Debian's numpy and pandas.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
    "The Python the module is built for (Debian's, with numpy and pandas)")
# Not in the sanitizer build: an ASan extension module needs the ASan runtime
# preloaded into python3.
if(RADARCAL_SANITIZE)
  message(STATUS "radarcal: no Python module in the sanitizer build")
  set(RADARCAL_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "radarcal: pybind11 or Python 3 not found; no Python module")
  set(RADARCAL_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "radarcal: Python module for ${Python3_EXECUTABLE}")
set(RADARCAL_PYTHON_MODULE ON PARENT_SCOPE)

pybind11_add_module(radarcal_python radarcal_module.cc)
set_target_properties(radarcal_python PROPERTIES
  OUTPUT_NAME radarcal
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(radarcal_python PRIVATE radarcal)
target_compile_options(radarcal_python PRIVATE -Wall -Wextra)

set(RADARCAL_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the Python module installs, relative to the prefix")
install(TARGETS radarcal_python
        LIBRARY DESTINATION ${RADARCAL_PYTHON_INSTALL_DIR})
