ll_add_test(test_lens SOURCES test_lens_geometry.cpp test_lens_render.cpp test_labeled_sampler.cpp test_lens_cli.cpp
            LIBS ll::lens ll::render_cpu ll::transfer)
