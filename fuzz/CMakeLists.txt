# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DLAYERLENS_FUZZ=ON
# (scripts/fuzz.sh does it). Debian's ITK 5.2 headers refuse any compiler but GCC
# (itk_compiler_detection.h: "Unsupported compiler"), so the targets link an ITK-free subset of
# ll::io built from the same sources: the RAW sidecar parser, the .inv3 reader and the plist parser.
set(ll_io_dir ${PROJECT_SOURCE_DIR}/src/io)
add_library(ll_io_fuzz_subset STATIC ${ll_io_dir}/raw_io.cpp ${ll_io_dir}/file_type.cpp ${ll_io_dir}/plist.cpp
                                     ${ll_io_dir}/inv3.cpp)
find_package(LibArchive REQUIRED)
target_link_libraries(ll_io_fuzz_subset PUBLIC ll::core PRIVATE nlohmann_json::nlohmann_json LibArchive::LibArchive ZLIB::ZLIB)
file(GLOB ll_fuzz_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${ll_fuzz_src})
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_compile_options(${n} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${n} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${n} PRIVATE ll_io_fuzz_subset)
endforeach()
