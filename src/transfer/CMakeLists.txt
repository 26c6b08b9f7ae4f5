file(GLOB ll_transfer_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_transfer ${ll_transfer_src})
add_library(ll::transfer ALIAS ll_transfer)
target_link_libraries(ll_transfer PUBLIC ll::core PRIVATE nlohmann_json::nlohmann_json)
