# ll::report: contact sheet, figure page, evaluation data file and table (fast, no data files),
# and `layerlens eval` end to end on a phantom (runs the binary).
ll_add_test(ll_test_report SOURCES test_report.cpp LIBS ll::report)
ll_add_test(ll_test_eval_cli SOURCES test_eval_cli.cpp LIBS ll::report ll::io)
add_dependencies(ll_test_eval_cli layerlens)
