ll_add_test(ll_test_io
  SOURCES test_nifti_io.cpp test_real_data.cpp test_raw_io.cpp test_inv3.cpp test_dicom.cpp test_bad_input.cpp
          test_cli_info.cpp test_dicom_multiframe.cpp test_dicom_pydicom.cpp
  LIBS ll::io nlohmann_json::nlohmann_json)
# The CLI tests run the layerlens binary.
add_dependencies(ll_test_io layerlens)
# The DICOM tests run this pydicom helper with Debian's /usr/bin/python3 (skipping without it).
configure_file(dicom_reference.py ${PROJECT_BINARY_DIR}/tests/io/dicom_reference.py COPYONLY)
