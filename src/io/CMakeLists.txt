# ll::io: readers and writers. Public dependency: ll::core only. ITK (NIfTI/NRRD/MetaImage via
# ImageIOBase, DICOM via GDCM), zlib, libarchive and nlohmann-json stay private. ITK headers are
# slow to compile, so they are confined to itk_volume_io.cpp and dicom_series.cpp (GDCM's to
# dicom_frames.cpp).
find_package(ITK 5.2 REQUIRED COMPONENTS ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta ITKIOGDCM)
find_package(LibArchive REQUIRED)
file(GLOB ll_io_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_io ${ll_io_src})
add_library(ll::io ALIAS ll_io)
target_link_libraries(ll_io PUBLIC ll::core
  PRIVATE PNG::PNG ZLIB::ZLIB nlohmann_json::nlohmann_json LibArchive::LibArchive ${ITK_LIBRARIES})
# ITK's headers are system headers for us: their warnings are not ours to fix under -Werror.
target_include_directories(ll_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
# dicom_frames.cpp uses GDCM itself (per-frame geometry of multi-frame objects): the GDCM that
# ITK's GDCM module was built with (Debian: the system libgdcm), by plain library names.
target_include_directories(ll_io SYSTEM PRIVATE ${ITKGDCM_INCLUDE_DIRS})
target_link_libraries(ll_io PRIVATE ${ITKGDCM_LIBRARIES})
