ll_add_test(ll_test_io
  SOURCES test_nifti_io.cpp test_real_data.cpp test_raw_io.cpp test_inv3.cpp test_dicom.cpp test_bad_input.cpp
          test_cli_info.cpp test_nifti_frames.cpp test_nifti_battery.cpp test_dicom_multiframe.cpp
          test_dicom_pydicom.cpp test_header_prechecks.cpp
  LIBS ll::io nlohmann_json::nlohmann_json ZLIB::ZLIB)
# The CLI tests run the layerlens binary.
add_dependencies(ll_test_io layerlens)
# Generators run with Debian's /usr/bin/python3 (the tests skip without nibabel / pydicom):
# the nibabel battery and the pydicom reference dumper, found beside the build tree's bin/ folder.
configure_file(nibabel_battery.py ${PROJECT_BINARY_DIR}/tests/io/nibabel_battery.py COPYONLY)
configure_file(dicom_reference.py ${PROJECT_BINARY_DIR}/tests/io/dicom_reference.py COPYONLY)
