# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DLAYERLENS_FUZZ=ON.
file(GLOB ll_fuzz_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${ll_fuzz_src})
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_compile_options(${n} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${n} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${n} PRIVATE ll::io)
endforeach()
