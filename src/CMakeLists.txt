# One library per module; links follow DESIGN.md's table.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(transfer)
add_subdirectory(lens)
add_subdirectory(render)
add_subdirectory(mri)
add_subdirectory(gesture)
add_subdirectory(app)
