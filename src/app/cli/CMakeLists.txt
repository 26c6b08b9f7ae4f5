# The `layerlens` command. Each subcommand lives in its own cmd_*.cpp and registers itself
# through commands.hpp; main.cpp only parses and maps errors to exit codes.
file(GLOB ll_cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cpp)
add_library(ll_cli_commands STATIC ${ll_cli_src})
target_link_libraries(ll_cli_commands PUBLIC ll::io ll::transfer ll::lens ll::render_cpu ll::render_cuda ll::mri ll::report ll::bids ll::gesture
                                             ll::controller ll::scene ll::viewer_core ll::video CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(layerlens main.cpp)
target_link_libraries(layerlens PRIVATE ll_cli_commands)
set_target_properties(layerlens PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${LAYERLENS_BUILD_BIN})
add_dependencies(layerlens ll_presets ll_eval_data)
install(TARGETS layerlens RUNTIME DESTINATION bin)
