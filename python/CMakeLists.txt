# The `meshwave` Python module (pybind11 over libmeshwave.so; docs/PYTHON.md).
# Built when pybind11 (Debian: pybind11-dev) and the Python development files
# are found; MESHWAVE_BUILD_PYTHON=OFF skips it.
option(MESHWAVE_BUILD_PYTHON "Build the meshwave Python module when pybind11 is found" ON)
if(NOT MESHWAVE_BUILD_PYTHON OR MESHWAVE_FUZZ)
  return()
endif()
# Debian's python3 by default (the one python3-numpy and pybind11-dev are
# for), not whichever python3 comes first on PATH (a pyenv or venv shim);
# -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the meshwave module is built for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT pybind11_FOUND)
  message(STATUS "meshwave: pybind11 or the Python development files not found: no Python module")
  return()
endif()
message(STATUS "meshwave: Python module for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

# NO_EXTRAS: no link-time optimization (CI time); visibility is hidden already.
pybind11_add_module(meshwave_python NO_EXTRAS meshwave_python.cpp)
target_link_libraries(meshwave_python PRIVATE meshwave_shared)
set_target_properties(meshwave_python PROPERTIES
  OUTPUT_NAME meshwave
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  INSTALL_RPATH "$ORIGIN/../..")
set(MESHWAVE_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
    CACHE STRING "Where `cmake --install` puts the Python module (relative to the prefix)")
install(TARGETS meshwave_python LIBRARY DESTINATION ${MESHWAVE_PYTHON_INSTALL_DIR})
# For tests/CMakeLists.txt: the interpreter the module was built for.
set(MESHWAVE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")
