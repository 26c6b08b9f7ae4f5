# render/common: what every backend needs beside the kernel (host code, no CUDA):
# the Renderer interface, the brick grid, the step-corrected and lens tables, the coarse-frame
# upscale. Its loops over a whole grid run on oneTBB (inside the calling backend's arena).
# ll::render_cpu and ll::render_cuda both link it; neither links the other.
add_library(ll_render_common brick_grid.cpp step_tables.cpp lens_tables.cpp skip_flags.cpp upscale.cpp)
add_library(ll::render_common ALIAS ll_render_common)
target_link_libraries(ll_render_common PUBLIC ll::render_kernel ll::transfer ll::lens PRIVATE TBB::tbb)
