ll_add_test(test_render SOURCES test_render_kernel.cpp test_render_cpu.cpp test_render_golden.cpp test_isa.cpp test_render_packets.cpp test_render_grid.cpp
            LIBS ll::render_cpu ll::transfer ll::io)
target_compile_definitions(test_render PRIVATE
  LAYERLENS_RENDER_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  LAYERLENS_VTK_TF="${PROJECT_SOURCE_DIR}/../shared/baselines/vtk/tf")
# `layerlens render` / `bench` end to end (runs the binary).
ll_add_test(test_render_cli SOURCES test_render_cli.cpp LIBS ll::io nlohmann_json::nlohmann_json)
add_dependencies(test_render_cli layerlens)
# The renderer's memory budget, gradient storage and background gradient build.
ll_add_test(test_render_memory SOURCES test_render_memory.cpp LIBS ll::render_cpu ll::transfer)
