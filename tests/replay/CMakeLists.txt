ll_add_test(ll_test_replay SOURCES test_render_replay.cpp LIBS ll::io)
