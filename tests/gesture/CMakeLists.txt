find_package(Boost 1.74 REQUIRED)
ll_add_test(ll_test_gesture
  SOURCES test_frame_json.cpp test_filters.cpp test_circles.cpp test_evaluation.cpp test_recognizer.cpp test_recordings.cpp test_event_json.cpp
  LIBS ll::gesture nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
# The live stream against the fault-injecting service (fault_server.hpp): its own executable, so
# that the ThreadSanitizer build (scripts/tsan.sh) builds just this, not the recognizer tests.
ll_add_test(ll_test_leap
  SOURCES test_live.cpp test_faults.cpp fault_server.cpp
  LIBS ll::gesture ll::controller nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
