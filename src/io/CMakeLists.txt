file(GLOB ll_io_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_io ${ll_io_src})
add_library(ll::io ALIAS ll_io)
target_link_libraries(ll_io PUBLIC ll::core PRIVATE PNG::PNG ZLIB::ZLIB nlohmann_json::nlohmann_json)
