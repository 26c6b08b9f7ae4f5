# lens: lens parameters and the screen-space ROI test (host-device, lens.hpp), and the host-side
# TFs that apply inside and outside a lens (lens_tf.hpp).
file(GLOB ll_lens_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_lens ${ll_lens_src})
add_library(ll::lens ALIAS ll_lens)
target_link_libraries(ll_lens PUBLIC ll::core ll::transfer)
