# The `nrg` Python module: build/<tree>/python/nrg.cpython-*.so (put that folder on PYTHONPATH).
pybind11_add_module(nrg_python MODULE NO_EXTRAS
  src/module.cpp
  src/arrays.cpp
  src/detect_bindings.cpp
)
set_target_properties(nrg_python PROPERTIES
  OUTPUT_NAME nrg
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(nrg_python PRIVATE nrg::nrg)
nrg_set_warnings(nrg_python)

if(NRG_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE NRG_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(NRG_PYTEST_MISSING)
    message(WARNING "nrg: ${Python_EXECUTABLE} lacks numpy or pytest (Debian: python3-numpy python3-pytest); "
                    "the test 'python' will fail until they are installed")
  endif()
  add_test(NAME python
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # COST: ctest starts it first (48 tests in one process, the longest in the Release tree).
  set_tests_properties(python PROPERTIES
    TIMEOUT 900
    COST 100
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;NRG_CLI=$<TARGET_FILE:nrg_cli>;NRG_DATA_DIR=${NRG_DATA_DIR};NRG_EXAMPLES_DIR=${CMAKE_CURRENT_SOURCE_DIR}/examples")
endif()
