# The Python package's pytest suite (docs/python.md), run by ctest as one test: python_api.
# Built only with the package (LAYERLENS_PYTHON); without pytest the test is skipped (exit 77).
if(NOT LAYERLENS_HAVE_PYTHON OR NOT TARGET ll_python)
  return()
endif()
add_test(NAME python_api
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.py -q -p no:cacheprovider
          --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_api PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LAYERLENS_BIN_DIR=${PROJECT_BINARY_DIR};LAYERLENS_PRESETS=${PROJECT_SOURCE_DIR}/presets;LAYERLENS_DEFAULT_DATA=${LAYERLENS_DATA}"
  SKIP_RETURN_CODE 77 TIMEOUT 600)
