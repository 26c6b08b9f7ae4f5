# The docs' links and the README's commands (runs the layerlens binary for their --help).
ll_add_test(ll_test_docs SOURCES test_docs.cpp markdown_links.cpp LIBS)
# The checkout whose README.md and docs/ are checked ($LAYERLENS_SOURCE_DIR overrides it); a test
# binary, never installed.
target_compile_definitions(ll_test_docs PRIVATE LAYERLENS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(ll_test_docs layerlens)
if(TARGET layerlens-viewer)
  add_dependencies(ll_test_docs layerlens-viewer)
endif()
