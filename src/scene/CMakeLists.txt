# ll::scene: what an input path means (a file, a DICOM folder, a `layerlens mri` folder,
# layers.nii.gz + layers.json), the default transfer function and view for it, and the parsers
# of the command-line vocabulary (number lists, sizes) that the CLI and the viewer share.
file(GLOB ll_scene_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_scene ${ll_scene_src})
add_library(ll::scene ALIAS ll_scene)
target_link_libraries(ll_scene PUBLIC ll::core ll::io ll::transfer ll::lens ll::mri ll::render_kernel CLI11::CLI11)
