ll_add_test(ll_test_mri SOURCES test_brain_extraction.cpp LIBS ll::mri)
