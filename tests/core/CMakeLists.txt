ll_add_test(ll_test_core SOURCES test_volume.cpp test_math.cpp LIBS ll::core)
