ll_add_test(ll_test_core SOURCES test_volume.cpp test_math.cpp LIBS ll::core)
# Progress renderers on a fake clock (fast), and `layerlens --progress ...` end to end.
ll_add_test(ll_test_progress SOURCES test_progress.cpp LIBS ll::core nlohmann_json::nlohmann_json Threads::Threads)
ll_add_test(ll_test_progress_cli SOURCES test_progress_cli.cpp LIBS ll::io ll::mri nlohmann_json::nlohmann_json)
add_dependencies(ll_test_progress_cli layerlens)
