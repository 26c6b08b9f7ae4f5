ll_add_test(ll_test_controller SOURCES test_controller.cpp LIBS ll::controller)
