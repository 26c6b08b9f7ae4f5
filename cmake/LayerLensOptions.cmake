# Warnings, sanitizers and the one interface target every module links to.
add_library(ll_options INTERFACE)
add_library(ll::options ALIAS ll_options)
target_compile_options(ll_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wno-missing-field-initializers>)
if(LAYERLENS_WERROR)
  target_compile_options(ll_options INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()
if(LAYERLENS_SANITIZE)
  target_compile_options(ll_options INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer>)
  # GCC 12's flow warnings misfire on libstdc++ inlined under the sanitizers' instrumentation
  # (e.g. -Wrestrict on std::string appends); the Release build keeps them as errors.
  target_compile_options(ll_options INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict -Wno-maybe-uninitialized -Wno-stringop-overflow -Wno-array-bounds -Wno-stringop-overread>)
  target_link_options(ll_options INTERFACE -fsanitize=address,undefined)
endif()
target_include_directories(ll_options INTERFACE ${PROJECT_SOURCE_DIR}/src)
# Where the installed/dev presets live: the CLI looks here when no install prefix holds them.
target_compile_definitions(ll_options INTERFACE
  LAYERLENS_SOURCE_PRESETS="${PROJECT_SOURCE_DIR}/presets"
  LAYERLENS_INSTALL_PRESETS="${CMAKE_INSTALL_PREFIX}/share/layerlens/presets")

find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
