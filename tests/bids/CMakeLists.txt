# ll::bids on fake BIDS trees (fast), and the Snakemake workflow on the shared T1s
# (BidsWorkflow.*: minutes, see docs/bids.md; select or skip them with ctest -R/-E BidsWorkflow).
ll_add_test(ll_test_bids SOURCES test_bids.cpp LIBS ll::bids nlohmann_json::nlohmann_json)

# Not in the sanitizer build: the Release suite runs them, and under ASan the pipelines they run
# (three subjects, three times) would take most of CI's time.
if(NOT LAYERLENS_SANITIZE)
add_executable(ll_test_bids_workflow test_bids_workflow.cpp)
target_link_libraries(ll_test_bids_workflow PRIVATE ll_test_support ll::bids ll::io nlohmann_json::nlohmann_json)
target_compile_definitions(ll_test_bids_workflow PRIVATE LAYERLENS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                         LAYERLENS_TEST_TMP_DIR="${PROJECT_BINARY_DIR}/tests/tmp")
add_dependencies(ll_test_bids_workflow layerlens)
# Registered one by one (not discovered) for the fixture: Local's output is what Slurm and
# Resume compare with. RUN_SERIAL: each runs pipelines on both cores.
foreach(t Local Slurm Resume)
  add_test(NAME BidsWorkflow.${t} COMMAND ll_test_bids_workflow --gtest_filter=BidsWorkflow.${t})
  set_tests_properties(BidsWorkflow.${t} PROPERTIES ENVIRONMENT "LAYERLENS_BIN_DIR=${PROJECT_BINARY_DIR}" TIMEOUT 1800
                       RUN_SERIAL TRUE SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
set_tests_properties(BidsWorkflow.Local PROPERTIES FIXTURES_SETUP bids_local)
set_tests_properties(BidsWorkflow.Slurm BidsWorkflow.Resume PROPERTIES FIXTURES_REQUIRED bids_local)
endif()
