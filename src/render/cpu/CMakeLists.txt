file(GLOB ll_render_cpu_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_render_cpu ${ll_render_cpu_src})
add_library(ll::render_cpu ALIAS ll_render_cpu)
target_link_libraries(ll_render_cpu PUBLIC ll::render_kernel ll::transfer ll::lens TBB::tbb)
