file(GLOB ll_gesture_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_gesture ${ll_gesture_src})
add_library(ll::gesture ALIAS ll_gesture)
target_link_libraries(ll_gesture PUBLIC ll::core)
