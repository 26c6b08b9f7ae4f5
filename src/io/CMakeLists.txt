# ll::io: readers and writers. Public dependency: ll::core only. ITK (NRRD/MetaImage via
# ImageIOBase, DICOM via GDCM), nifti_clib (NIfTI), zlib, libarchive and nlohmann-json stay
# private. ITK headers are slow to compile, so they are confined to itk_volume_io.cpp and
# dicom_series.cpp (GDCM's to dicom_frames.cpp).
#
# ITK's own NIfTI module (ITKIONIFTI / ITKniftiio) must not be linked into anything that links
# ll::io: it exports nifti_clib's C symbols (nifti_image_read, znzopen, ...) for the NIfTI-1 API with
# other struct layouts, and the dynamic linker would bind our NIfTI-2 calls to it.
find_package(ITK 5.2 REQUIRED COMPONENTS ITKIOImageBase ITKIONRRD ITKIOMeta ITKIOGDCM)
# nifti_clib 3 (Debian libnifti2-dev). Its NIFTIConfig.cmake points at /usr/lib instead of the
# multiarch folder (broken in Debian 12) and no .pc file ships, so the library is found by name.
find_path(NIFTI2_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
find_package(LibArchive REQUIRED)
file(GLOB ll_io_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ll_io ${ll_io_src})
add_library(ll::io ALIAS ll_io)
target_link_libraries(ll_io PUBLIC ll::core
  PRIVATE PNG::PNG ZLIB::ZLIB nlohmann_json::nlohmann_json LibArchive::LibArchive ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY}
          ${ITK_LIBRARIES})
# ITK's headers are system headers for us: their warnings are not ours to fix under -Werror.
# nifti_clib first: ITK ships its own (older) znzlib.h and nifti1.h in its include folder.
target_include_directories(ll_io SYSTEM PRIVATE ${NIFTI2_INCLUDE_DIR} ${ITK_INCLUDE_DIRS})
# dicom_frames.cpp uses GDCM itself (per-frame geometry of multi-frame objects): the GDCM that
# ITK's GDCM module was built with (Debian: the system libgdcm), by plain library names.
target_include_directories(ll_io SYSTEM PRIVATE ${ITKGDCM_INCLUDE_DIRS})
target_link_libraries(ll_io PRIVATE ${ITKGDCM_LIBRARIES})
