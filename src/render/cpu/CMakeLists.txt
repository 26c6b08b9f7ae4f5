# render/cpu: tiles on a oneTBB arena; the tile body is compiled once per instruction set and
# chosen at run time (LAYERLENS_SIMD=AUTO: scalar, AVX2, AVX-512; AVX2: scalar and AVX2) or
# scalar only (LAYERLENS_SIMD=SCALAR).
add_library(ll_render_cpu cpu_renderer.cpp footprint.cpp step_tables.cpp lens_tables.cpp tiles_scalar.cpp)
add_library(ll::render_cpu ALIAS ll_render_cpu)
target_link_libraries(ll_render_cpu PUBLIC ll::render_kernel ll::transfer ll::lens TBB::tbb)
if(LAYERLENS_SIMD MATCHES "^(AUTO|AVX2)$" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(ll_render_cpu PRIVATE tiles_avx2.cpp)
  set_source_files_properties(tiles_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-mbmi2;-mf16c")
  target_compile_definitions(ll_render_cpu PUBLIC LAYERLENS_HAVE_AVX2_TILES)
  if(LAYERLENS_SIMD STREQUAL "AUTO")
    target_sources(ll_render_cpu PRIVATE tiles_avx512.cpp)
    set_source_files_properties(tiles_avx512.cpp PROPERTIES
      COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512dq;-mavx512vl;-mavx2;-mfma;-mbmi2;-mprefer-vector-width=512")
    target_compile_definitions(ll_render_cpu PUBLIC LAYERLENS_HAVE_AVX512_TILES)
  endif()
endif()
