add_library(ll_core volume.cpp huge_pages.cpp error.cpp atomic_file.cpp install_paths.cpp progress_reporter.cpp progress_terminal.cpp)
add_library(ll::core ALIAS ll_core)
target_link_libraries(ll_core PUBLIC ll::options PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
