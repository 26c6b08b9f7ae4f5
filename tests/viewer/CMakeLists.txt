# Viewer tests. The render thread, options and view maths run headless (always built); the
# window test runs layerlens-viewer through `layerlens view` under a display (skips without one).
ll_add_test(test_viewer_core SOURCES test_render_worker.cpp test_viewer_options.cpp
            LIBS ll::viewer_core)
ll_add_test(test_viewer_window SOURCES test_viewer_window.cpp LIBS ll::io)
if(TARGET layerlens-viewer)
  add_dependencies(test_viewer_window layerlens-viewer layerlens)
  target_compile_definitions(test_viewer_window PRIVATE LAYERLENS_HAVE_VIEWER=1)
endif()
