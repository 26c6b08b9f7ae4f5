# cli_lens_options.cpp is compiled in directly so the lens tests do not wait for every CLI command.
ll_add_test(test_lens SOURCES test_lens_geometry.cpp test_lens_render.cpp test_labeled_sampler.cpp test_lens_cli.cpp test_lens_outline.cpp
            ${PROJECT_SOURCE_DIR}/src/app/cli/cli_lens_options.cpp
            LIBS ll::lens ll::render_cpu ll::transfer ll::scene CLI11::CLI11)
# `layerlens figures` end to end (runs the binary).
ll_add_test(test_figures_cli SOURCES test_figures_cli.cpp LIBS ll::io ll::mri)
add_dependencies(test_figures_cli layerlens)
