# render/kernel: header-only host-device code shared by the CPU and CUDA backends.
add_library(ll_render_kernel INTERFACE)
add_library(ll::render_kernel ALIAS ll_render_kernel)
target_link_libraries(ll_render_kernel INTERFACE ll::core)
add_subdirectory(common)
add_subdirectory(cpu)
add_subdirectory(cuda)
