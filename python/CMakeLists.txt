# The towsim Python package: the pybind11 module _towsim next to towsim/__init__.py in build/python, which
# Debian's python3 imports with PYTHONPATH=build/python (tests/python/test_package.py).
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${TOWSIM_PYTHON})
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "TOWSIM_PYTHON_PACKAGE needs pybind11: install the Debian packages 'pybind11-dev python3-dev' "
                      "(or configure with -DTOWSIM_PYTHON_PACKAGE=OFF).")
endif()
pybind11_add_module(_towsim module.cpp)
target_link_libraries(_towsim PRIVATE towsim_core)
set(TOWSIM_PY_PACKAGE ${CMAKE_BINARY_DIR}/python/towsim)
set_target_properties(_towsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TOWSIM_PY_PACKAGE})
configure_file(towsim/__init__.py ${TOWSIM_PY_PACKAGE}/__init__.py COPYONLY)
