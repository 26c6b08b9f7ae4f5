file(GLOB ll_mri_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_mri ${ll_mri_src})
add_library(ll::mri ALIAS ll_mri)
target_link_libraries(ll_mri PUBLIC ll::core)
