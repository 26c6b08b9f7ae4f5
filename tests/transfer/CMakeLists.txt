ll_add_test(ll_test_transfer
  SOURCES test_trapezoid.cpp test_tables.cpp test_tf_io.cpp test_auto_tf.cpp test_tf_plot.cpp test_cli_tf.cpp
  LIBS ll::transfer ll::io)
target_compile_definitions(ll_test_transfer PRIVATE
  LAYERLENS_SHARED_BASELINES="${PROJECT_SOURCE_DIR}/../shared/baselines")
