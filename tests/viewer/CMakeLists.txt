# Viewer tests. The render thread, options, slices, cursor, sessions and view maths run headless
# (always built); the window test runs layerlens-viewer through `layerlens view` under a display
# (skips without one) and `layerlens render --session` against the viewer core's render.
ll_add_test(test_viewer_core SOURCES test_render_worker.cpp test_viewer_options.cpp test_slices_cursor.cpp
            test_clip_tool.cpp
            LIBS ll::viewer_core)
ll_add_test(test_viewer_window SOURCES test_viewer_window.cpp LIBS ll::io ll::viewer_core)
add_dependencies(test_viewer_window layerlens)
if(TARGET layerlens-viewer)
  add_dependencies(test_viewer_window layerlens-viewer)
  target_compile_definitions(test_viewer_window PRIVATE LAYERLENS_HAVE_VIEWER=1)
endif()
