ll_add_test(ll_test_mri SOURCES test_brain_extraction.cpp test_segmentation.cpp LIBS ll::mri)
