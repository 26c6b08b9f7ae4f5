# Warnings, sanitizers and the one interface target every module links to.
# ll_options is exported with the libraries (LayerLens::options, cmake/LayerLensPackage.cmake):
# what a consumer needs from it (C++20, the include root, the sanitizer runtime of a sanitized
# build) is usage requirement; the warning flags are ours only ($<BUILD_INTERFACE>).
add_library(ll_options INTERFACE)
add_library(ll::options ALIAS ll_options)
target_compile_features(ll_options INTERFACE cxx_std_20)
target_compile_options(ll_options INTERFACE
  $<BUILD_INTERFACE:$<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wno-missing-field-initializers>>)
if(LAYERLENS_WERROR)
  target_compile_options(ll_options INTERFACE $<BUILD_INTERFACE:$<$<COMPILE_LANGUAGE:CXX>:-Werror>>)
endif()
if(LAYERLENS_SANITIZE)
  target_compile_options(ll_options INTERFACE
    $<BUILD_INTERFACE:$<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer>>)
  # GCC 12's flow warnings misfire on libstdc++ inlined under the sanitizers' instrumentation
  # (e.g. -Wrestrict on std::string appends); the Release build keeps them as errors.
  target_compile_options(ll_options INTERFACE
    $<BUILD_INTERFACE:$<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict -Wno-maybe-uninitialized -Wno-stringop-overflow -Wno-array-bounds -Wno-stringop-overread>>)
  # Consumers of sanitized static libraries link the sanitizer runtimes too.
  target_link_options(ll_options INTERFACE -fsanitize=address,undefined)
endif()
# The version comes from project(VERSION) once, through a generated header (core/version.hpp).
configure_file(${PROJECT_SOURCE_DIR}/src/core/version.hpp.in ${PROJECT_BINARY_DIR}/generated/core/version.hpp @ONLY)
# Headers are included from the source root ("io/volume_io.hpp"); installed, from include/layerlens.
target_include_directories(ll_options INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:include/layerlens>)
# No absolute path of the source or install tree is compiled into a binary: executables find
# their presets relative to themselves (bin/../share/layerlens/presets), in the build tree as
# installed. The build tree mirrors the install layout: bin/ and share/layerlens/{presets,eval}.
set(LAYERLENS_BUILD_BIN ${PROJECT_BINARY_DIR}/bin)
add_custom_target(ll_presets ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/presets ${PROJECT_BINARY_DIR}/share/layerlens/presets
  COMMENT "presets -> share/layerlens/presets")
# The evaluation's datasets and targets (`layerlens eval`), found the same way.
add_custom_target(ll_eval_data ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/eval ${PROJECT_BINARY_DIR}/share/layerlens/eval
  COMMENT "eval -> share/layerlens/eval")

find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
