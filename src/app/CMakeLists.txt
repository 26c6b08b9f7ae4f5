add_subdirectory(controller)
add_subdirectory(viewer)
add_subdirectory(cli)
