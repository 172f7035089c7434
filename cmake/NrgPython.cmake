# The Python module (pybind11). On by default when Python 3 (with its headers) and pybind11 are
# found; off in the sanitizer and fuzz trees, whose runtime a Python interpreter cannot load.
option(NRG_BUILD_PYTHON "Build the Python module (needs python3-dev, pybind11-dev; tests: python3-numpy, python3-pytest)" ON)
set(NRG_PYTHON_ENABLED OFF)
if(NRG_BUILD_PYTHON AND NOT NRG_SANITIZE AND NOT NRG_BUILD_FUZZ)
  # Debian's interpreter sees Debian's numpy and pytest; a python3 earlier on PATH (pyenv, venv)
  # may not. Pass -DPython_EXECUTABLE=... to build for another one.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    set(NRG_PYTHON_ENABLED ON)
    message(STATUS "nrg: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")
  else()
    message(WARNING "nrg: the Python module is not built: install the Debian packages python3-dev and pybind11-dev "
                    "(or run: sudo scripts/install-deps.sh), or pass -DNRG_BUILD_PYTHON=OFF")
  endif()
endif()
