# libFuzzer targets (clang only): scripts/fuzz.sh configures the whole project with clang,
# -fsanitize=fuzzer-no-link,address,undefined and -DLAYERLENS_FUZZ=ON, and force-includes
# itk_clang_compat.h so that the ITK code of ll::io and ll::mri compiles under clang (Debian's ITK
# 5.2 headers refuse any compiler but GCC). Every fuzz_*.cpp is one target over the public entry
# point a user's bytes reach; make_seeds writes the seed corpora at fuzz time.
file(GLOB ll_fuzz_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${ll_fuzz_src})
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_compile_options(${n} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${n} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${n} PRIVATE ll::io ll::transfer ll::gesture ll::mri)
endforeach()
# Sessions are the viewer's: session.cpp is compiled in alone, with the controller's view mapping
# it uses (ll::viewer_core pulls in the CPU renderer, whose _Float16 tables clang 14 cannot compile
# for x86).
target_sources(fuzz_session PRIVATE ${PROJECT_SOURCE_DIR}/src/app/viewer/core/session.cpp)
target_link_libraries(fuzz_session PRIVATE ll::controller nlohmann_json::nlohmann_json)
add_executable(make_seeds make_seeds.cpp)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/downsample.hpp
target_include_directories(make_seeds SYSTEM PRIVATE ${NIFTI2_INCLUDE_DIR})
target_link_libraries(make_seeds PRIVATE ll::io ll::gesture nlohmann_json::nlohmann_json ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY}
                                         ZLIB::ZLIB)
