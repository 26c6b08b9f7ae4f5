add_subdirectory(controller)
add_subdirectory(cli)
add_subdirectory(viewer)
