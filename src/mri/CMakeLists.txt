# ll::mri: brain extraction, bias correction, tissue segmentation, band remap (depends on core only).
file(GLOB ll_mri_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_mri ${ll_mri_src})
add_library(ll::mri ALIAS ll_mri)
target_link_libraries(ll_mri PUBLIC ll::core PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
# ITK only for N4 (n4_bias.cpp); its headers stay out of every other file.
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKBiasCorrection ITKSmoothing ITKImageGrid)
target_link_libraries(ll_mri PRIVATE ${ITK_LIBRARIES})
