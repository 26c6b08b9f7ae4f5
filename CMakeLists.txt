cmake_minimum_required(VERSION 3.25)
project(LayerLens VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LAYERLENS_WERROR "Treat warnings as errors" OFF)
option(LAYERLENS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LAYERLENS_TESTS "Build tests" ON)
option(LAYERLENS_BENCH "Build Google Benchmark programs" ON)
option(LAYERLENS_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(LAYERLENS_VIEWER AUTO CACHE STRING "Build the desktop viewer: ON, OFF or AUTO")
set(LAYERLENS_CUDA AUTO CACHE STRING "Build the CUDA backend: ON, OFF or AUTO (on when nvcc is found)")
set(LAYERLENS_SIMD AUTO CACHE STRING "SIMD for the CPU renderer: AUTO (runtime dispatch: scalar, AVX2, AVX-512), AVX2 (scalar and AVX2), SCALAR")

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(LayerLensOptions)
# install() lines without a COMPONENT (the programs, the presets) make the runtime package;
# the libraries' headers and CMake package are component dev (cmake/LayerLensPackage.cmake).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)

add_subdirectory(src)
if(LAYERLENS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LAYERLENS_BENCH)
  add_subdirectory(bench)
endif()
if(LAYERLENS_FUZZ)
  add_subdirectory(fuzz)
endif()
# The exported CMake package, find_package(LayerLens): one line per library (LayerLens::<name>),
# with the folders under src/ whose headers are public, and the third-party packages that
# consumers must find again (static libraries carry their private links).
include(LayerLensPackage)
ll_export_library(ll_options options)
ll_export_library(ll_core core HEADERS core)
ll_export_library(ll_io io HEADERS io EXCLUDE io/itk_support.hpp io/itk_volume_io.hpp)
ll_export_library(ll_transfer transfer HEADERS transfer)
ll_export_library(ll_lens lens HEADERS lens)
ll_export_library(ll_render_kernel render_kernel HEADERS render/kernel)
ll_export_library(ll_render_cpu render_cpu HEADERS render render/cpu
                  EXCLUDE render/cpu/tiles_impl.hpp render/cpu/packet_march.hpp render/cpu/tile_job.hpp)
ll_export_library(ll_mri mri HEADERS mri)
ll_export_library(ll_gesture gesture HEADERS gesture)
ll_export_library(ll_report report HEADERS report)
ll_export_dependency(Threads)
ll_export_dependency(TBB)
ll_export_dependency(nlohmann_json)
ll_export_dependency(PNG)
ll_export_dependency(ZLIB)
ll_export_dependency(LibArchive)
ll_export_dependency(Boost 1.74)
# The union of io's and mri's ITK components (Debian's ITK 5.2 loads all its modules anyway).
ll_export_dependency(ITK 5.2 COMPONENTS ITKCommon ITKIOImageBase ITKIONRRD ITKIOMeta ITKIOGDCM ITKBiasCorrection
                     ITKSmoothing ITKImageGrid)
ll_package_finish()

add_subdirectory(examples)

install(DIRECTORY presets/ DESTINATION share/layerlens/presets)
install(DIRECTORY eval/ DESTINATION share/layerlens/eval)
