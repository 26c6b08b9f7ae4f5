# CUDA backend (issue 9): CPU/CUDA parity on the real CT and a layered MRI, with and without a
# lens. Built in every configuration (ll::render_cuda is a host-only stub without CUDA); the GPU
# tests skip with the reason when no device answers.
ll_add_test(test_cuda SOURCES test_cuda_parity.cpp test_cuda_cli.cpp
            LIBS ll::render_cuda ll::render_cpu ll::lens ll::transfer ll::io)
add_dependencies(test_cuda layerlens)
