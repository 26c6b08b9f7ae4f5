# The command-line vocabulary end to end: the shared options and defaults across commands, and
# docs/cli.md kept equal to what `--help` prints.
ll_add_test(test_cli_vocabulary SOURCES test_cli_vocabulary.cpp LIBS ll::io nlohmann_json::nlohmann_json)
add_dependencies(test_cli_vocabulary layerlens)
add_test(NAME cli_doc_up_to_date
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/make_cli_doc.sh --check $<TARGET_FILE:layerlens>
                 ${PROJECT_SOURCE_DIR}/docs/cli.md)
# `cmake --build build --target cli_doc` regenerates the page.
add_custom_target(cli_doc COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/make_cli_doc.sh $<TARGET_FILE:layerlens>
                                  ${PROJECT_SOURCE_DIR}/docs/cli.md
                  DEPENDS layerlens VERBATIM)
