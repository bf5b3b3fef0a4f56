# The Python module (issue 15): build/python/enrich/ is the package (the
# compiled _enrich and __init__.py), used with PYTHONPATH=build/python.
# pybind11, Python's headers, numpy, pytest, matplotlib and mpmath are Debian
# packages (.ci/setup installs them); no pip.
# Debian's python3 is the one whose numpy, pytest and matplotlib the
# packages install (another Python first on PATH would lack them).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
enrich_require(Python3_FOUND python3-dev "Python 3 and its headers (the Python module)")
find_package(pybind11 2.10 CONFIG QUIET)
enrich_require(pybind11_FOUND pybind11-dev "pybind11 (the Python module)")
pybind11_add_module(enrich_python module.cpp)
target_link_libraries(enrich_python PRIVATE enrich_lib)
set(ENRICH_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "the built Python package's parent")
set(ENRICH_PYTHON ${Python3_EXECUTABLE} CACHE INTERNAL "the Python that runs the module's tests")
set_target_properties(enrich_python PROPERTIES OUTPUT_NAME _enrich LIBRARY_OUTPUT_DIRECTORY ${ENRICH_PYTHON_DIR}/enrich)
configure_file(enrich/__init__.py ${ENRICH_PYTHON_DIR}/enrich/__init__.py COPYONLY)
