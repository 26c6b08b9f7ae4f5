file(GLOB ll_lens_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_lens ${ll_lens_src})
add_library(ll::lens ALIAS ll_lens)
target_link_libraries(ll_lens PUBLIC ll::core)
