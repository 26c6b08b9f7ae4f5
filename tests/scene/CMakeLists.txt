# ll::scene: the input resolver (phantoms written to a scratch folder, the real CT) and the
# shared parsers of the command-line vocabulary.
ll_add_test(test_scene SOURCES test_resolve_input.cpp test_parse.cpp LIBS ll::scene ll::io)
add_dependencies(test_scene ll_presets)
