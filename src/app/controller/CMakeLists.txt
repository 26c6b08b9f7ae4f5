file(GLOB ll_controller_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_controller ${ll_controller_src})
add_library(ll::controller ALIAS ll_controller)
# view_mapping turns a ViewState into the renderer's camera, model pose and lenses (shared by the
# viewer and `layerlens render --replay`).
target_link_libraries(ll_controller PUBLIC ll::core ll::gesture ll::lens ll::transfer ll::render_kernel)
