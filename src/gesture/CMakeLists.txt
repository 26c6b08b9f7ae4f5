# Hand frames, Leap/Ultraleap WebSocket client (Boost.Beast, header-only), recordings, poses and
# gestures. Depends on core only (plus third-party headers).
file(GLOB ll_gesture_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_gesture ${ll_gesture_src})
add_library(ll::gesture ALIAS ll_gesture)
find_package(Boost 1.74 REQUIRED)
target_link_libraries(ll_gesture PUBLIC ll::core nlohmann_json::nlohmann_json PRIVATE Boost::headers Threads::Threads)
