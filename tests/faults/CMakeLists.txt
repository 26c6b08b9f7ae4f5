# Faults a long batch meets, end to end through the layerlens binary: SIGKILL at random moments
# of `mri`, `convert`, a `render` turntable and `bids` (test_kill.cpp), and the memory cap of
# every command (test_mem_cap.cpp). ctest label "faults" (`ctest -L faults`); CI runs them with
# the rest. (ll_add_test's discovery properties, plus the label.)
add_executable(ll_test_faults test_kill.cpp test_mem_cap.cpp test_fuzz_findings.cpp kill_loop.cpp)
target_link_libraries(ll_test_faults PRIVATE ll_test_support ll::bids ll::io ll::mri ll::render_cpu ll::render_cuda ll::transfer
                                             ll::viewer_core nlohmann_json::nlohmann_json)
# The kill loops time their kills by a first uninterrupted run and run the pipelines on every
# core: RUN_SERIAL, so that a test beside them does not shift the kills out of the run.
gtest_discover_tests(ll_test_faults DISCOVERY_TIMEOUT 60 TEST_FILTER "KillLoop.*"
  PROPERTIES ENVIRONMENT "LAYERLENS_BIN_DIR=${PROJECT_BINARY_DIR}" TIMEOUT 900 LABELS faults RUN_SERIAL TRUE)
gtest_discover_tests(ll_test_faults DISCOVERY_TIMEOUT 60 TEST_FILTER "-KillLoop.*"
  PROPERTIES ENVIRONMENT "LAYERLENS_BIN_DIR=${PROJECT_BINARY_DIR}" TIMEOUT 600 LABELS faults)
add_dependencies(ll_test_faults layerlens)
target_compile_definitions(ll_test_faults PRIVATE LAYERLENS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The kill loops run the Release binary 20+ times per command; under the sanitizers (CI's second
# pass) they would take most of CI's time and test the same files: they skip there.
if(LAYERLENS_SANITIZE)
  target_compile_definitions(ll_test_faults PRIVATE LAYERLENS_SANITIZED=1)
endif()

# The viewer core's threads together (hand stream, GUI loop, render worker with the real CPU
# renderer): its own executable, so that the ThreadSanitizer build (scripts/tsan.sh) builds just
# this beside the other threaded tests.
find_package(Boost 1.74 REQUIRED)
ll_add_test(ll_test_viewer_threads
  SOURCES test_viewer_threads.cpp ${PROJECT_SOURCE_DIR}/tests/gesture/fault_server.cpp
  LIBS ll::viewer_core ll::gesture ll::controller nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
