# Analytic phantoms (fast), CLI checks, and the 2 mm real-data checks (Real2mm.*: a few
# seconds in Release; select or skip them with --gtest_filter / ctest -R/-E Real2mm).
ll_add_test(ll_test_mri SOURCES test_brain_extraction.cpp test_segmentation.cpp test_layers.cpp LIBS ll::mri)
ll_add_test(ll_test_mri_cli SOURCES test_mri_cli.cpp LIBS ll::mri ll::io nlohmann_json::nlohmann_json)
ll_add_test(ll_test_mri_real SOURCES test_mri_real.cpp LIBS ll::mri ll::io)
