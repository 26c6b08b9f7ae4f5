# The CUDA backend (issue 9). LAYERLENS_CUDA = ON / OFF / AUTO.
#   ON   nvcc must be found (configure error otherwise)
#   AUTO on when nvcc is found (on PATH, through CUDACXX, or at /usr/local/cuda/bin/nvcc)
#   OFF  never; ll::render_cuda is then a host-only stub whose cudaAvailable() says why
# ll::render_cuda exists in every configuration, so callers need no #ifdef: they ask
# cudaAvailable() at run time and fall back to the CPU. Its public header has no CUDA types.
#
# CUDA is enabled here, not at the top level, so a machine without the toolkit never sees it.
# The library is STATIC and links the static CUDA runtime (cudart_static): consumers in other
# directories (which do not enable CUDA) only need the imported runtime target, made GLOBAL
# below. With no driver at run time, cudart reports cudaErrorInsufficientDriver: no crash.
set(_ll_cuda_mode "${LAYERLENS_CUDA}")
string(TOUPPER "${_ll_cuda_mode}" _ll_cuda_mode)
if(NOT _ll_cuda_mode MATCHES "^(ON|OFF|AUTO|TRUE|FALSE|YES|NO|1|0)$")
  message(FATAL_ERROR "LAYERLENS_CUDA must be ON, OFF or AUTO (got '${LAYERLENS_CUDA}')")
endif()

set(_ll_cuda_on OFF)
if(NOT _ll_cuda_mode MATCHES "^(OFF|FALSE|NO|0)$")
  # nvcc is not on PATH on every machine: point CMake at the default toolkit location.
  if(NOT CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
    find_program(_ll_nvcc_on_path nvcc)
    if(NOT _ll_nvcc_on_path)
      set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc CACHE FILEPATH "CUDA compiler")
    endif()
  endif()
  # nvcc drives the host compiler: use the same g++ as the C++ code (same ABI, same C++20).
  if(NOT CMAKE_CUDA_HOST_COMPILER)
    set(CMAKE_CUDA_HOST_COMPILER "${CMAKE_CXX_COMPILER}" CACHE FILEPATH "Host compiler for nvcc")
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(_ll_cuda_on ON)
  elseif(_ll_cuda_mode STREQUAL "AUTO")
    message(STATUS "LayerLens: CUDA backend OFF (AUTO: no nvcc found)")
  else()
    message(FATAL_ERROR "LAYERLENS_CUDA=ON but no CUDA compiler was found (set CUDACXX or CMAKE_CUDA_COMPILER)")
  endif()
endif()

if(_ll_cuda_on)
  # sm_90 (H100) as SASS + PTX (the PTX JITs on newer GPUs: Blackwell). One architecture keeps
  # the CI compile short (the kernel is instantiated per voxel type x sampler x classifier);
  # for an A100 add 80-real: -DCMAKE_CUDA_ARCHITECTURES="80-real;90".
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES "90" CACHE STRING "CUDA architectures for the CUDA backend")
  endif()
  enable_language(CUDA)
  # CMake 3.25 knows nvcc's -std flags only up to C++17; nvcc >= 12 takes -std=c++20.
  if(NOT DEFINED CMAKE_CUDA20_STANDARD_COMPILE_OPTION AND CMAKE_CUDA_COMPILER_VERSION VERSION_GREATER_EQUAL 12.0)
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
  endif()
  find_package(CUDAToolkit REQUIRED)
  set_target_properties(CUDA::cudart_static PROPERTIES IMPORTED_GLOBAL TRUE)
  message(STATUS "LayerLens: CUDA backend ON (nvcc ${CMAKE_CUDA_COMPILER_VERSION}, archs ${CMAKE_CUDA_ARCHITECTURES})")
  add_library(ll_render_cuda STATIC cuda_renderer.cu cuda_available.cu cuda_gl_interop.cu cuda_memory.cpp)
  set_target_properties(ll_render_cuda PROPERTIES
    CUDA_STANDARD 20 CUDA_STANDARD_REQUIRED ON CUDA_RUNTIME_LIBRARY Static POSITION_INDEPENDENT_CODE ON)
  # Kernel statistics: registers and spills per kernel in the build log (-Xptxas -v is noisy; keep
  # it opt-in), fast float math where it does not change results (no --use_fast_math: parity).
  target_compile_options(ll_render_cuda PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall,-Wextra -Xcudafe=--display_error_number>)
  if(LAYERLENS_WERROR)
    target_compile_options(ll_render_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Werror=all-warnings>)
  endif()
  target_compile_definitions(ll_render_cuda PUBLIC LAYERLENS_HAVE_CUDA=1)
  target_link_libraries(ll_render_cuda PUBLIC ll::render_common PRIVATE CUDA::cudart_static)
else()
  add_library(ll_render_cuda STATIC cuda_stub.cpp cuda_memory.cpp)
  target_compile_definitions(ll_render_cuda PUBLIC LAYERLENS_HAVE_CUDA=0)
  target_link_libraries(ll_render_cuda PUBLIC ll::render_common)
endif()
add_library(ll::render_cuda ALIAS ll_render_cuda)
set(LAYERLENS_HAVE_CUDA ${_ll_cuda_on} CACHE INTERNAL "The CUDA backend is compiled")
set(LAYERLENS_HAVE_CUDA ${_ll_cuda_on} PARENT_SCOPE)
