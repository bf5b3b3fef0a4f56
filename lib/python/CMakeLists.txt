# The Python module (issue 15): build/python/enrich/ is the package (the
# compiled _enrich and __init__.py). build/bin/enrich-python runs the
# interpreter it is built for with the package on PYTHONPATH, so that the
# README's Python commands work wherever another python3 comes first on PATH.
# pybind11, Python's headers, numpy, pytest, matplotlib and mpmath are Debian
# packages (.ci/setup installs them); no pip.
#
# The interpreter: the python3 first on PATH when it has numpy and its own
# headers (a user's pyenv or conda Python with numpy), else Debian's
# /usr/bin/python3, whose numpy the packages install; -DPython3_EXECUTABLE=...
# chooses one explicitly.
if(NOT DEFINED Python3_EXECUTABLE)
  find_program(ENRICH_PATH_PYTHON python3 NO_CACHE)
  set(_usable FALSE)
  if(ENRICH_PATH_PYTHON)
    execute_process(
      COMMAND ${ENRICH_PATH_PYTHON} -c
        "import os, sysconfig, numpy; raise SystemExit(not os.path.exists(os.path.join(sysconfig.get_paths()['include'], 'Python.h')))"
      RESULT_VARIABLE _status OUTPUT_QUIET ERROR_QUIET)
    if(_status EQUAL 0)
      set(_usable TRUE)
    endif()
  endif()
  if(_usable)
    set(Python3_EXECUTABLE ${ENRICH_PATH_PYTHON})
  elseif(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
    if(ENRICH_PATH_PYTHON AND NOT ENRICH_PATH_PYTHON STREQUAL "/usr/bin/python3")
      message(STATUS "enrich: the python3 on PATH (${ENRICH_PATH_PYTHON}) has no numpy or no headers; "
                     "the Python module is built for /usr/bin/python3: run Python through build/bin/enrich-python")
    endif()
  endif()
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
enrich_require(Python3_FOUND python3-dev "Python 3 and its headers (the Python module)")
find_package(pybind11 2.10 CONFIG QUIET)
enrich_require(pybind11_FOUND pybind11-dev "pybind11 (the Python module)")
message(STATUS "enrich: the Python module is for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}); "
               "build/bin/enrich-python runs it")
pybind11_add_module(enrich_python module.cpp)
target_link_libraries(enrich_python PRIVATE enrich_lib)
set(ENRICH_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "the built Python package's parent")
set(ENRICH_PYTHON ${Python3_EXECUTABLE} CACHE INTERNAL "the Python that runs the module's tests")
set_target_properties(enrich_python PROPERTIES OUTPUT_NAME _enrich LIBRARY_OUTPUT_DIRECTORY ${ENRICH_PYTHON_DIR}/enrich)
# __init__.py names the interpreter in its ImportError when another one imports it.
set(ENRICH_PYTHON_VERSION "${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}")
configure_file(enrich/__init__.py ${ENRICH_PYTHON_DIR}/enrich/__init__.py @ONLY)
configure_file(enrich-python.in ${CMAKE_BINARY_DIR}/bin/enrich-python @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
