# The Python package's pytest suite (docs/python.md), run by ctest as one test: python_api.
# Built only with the package (LAYERLENS_PYTHON); without pytest the test is skipped (exit 77).
if(NOT LAYERLENS_HAVE_PYTHON OR NOT TARGET ll_python)
  return()
endif()
set(_ll_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LAYERLENS_BIN_DIR=${PROJECT_BINARY_DIR};LAYERLENS_DEFAULT_DATA=${LAYERLENS_DATA}")
if(LAYERLENS_SANITIZE)
  # An ASan-built extension must find the ASan runtime loaded first: preload it into the
  # (uninstrumented) interpreter; CPython's own allocations are not ours to leak-check.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _ll_asan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND _ll_py_env "LD_PRELOAD=${_ll_asan}" "ASAN_OPTIONS=detect_leaks=0")
endif()
add_test(NAME python_api
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.py -q -p no:cacheprovider
          --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_api PROPERTIES
  ENVIRONMENT "${_ll_py_env}"
  SKIP_RETURN_CODE 77 TIMEOUT 600)
