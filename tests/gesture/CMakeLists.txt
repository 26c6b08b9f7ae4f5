find_package(Boost 1.74 REQUIRED)
ll_add_test(ll_test_gesture
  SOURCES test_frame_json.cpp test_filters.cpp test_circles.cpp test_evaluation.cpp test_recognizer.cpp test_recordings.cpp test_live.cpp test_event_json.cpp
  LIBS ll::gesture nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
