# The desktop viewer (issue 8): a separate executable, so the CLI never links GLFW/ImGui.
#
# ll_viewer_core holds everything that needs no window (options, scene loading, the render
# thread, the placeholder renderer): it is always built, so its tests run even where the
# viewer cannot be (CI's sanitizer build sets LAYERLENS_VIEWER=OFF).
# layerlens-viewer is the GLFW 3 + OpenGL 3.3 + Dear ImGui program around it; it is built when
# LAYERLENS_VIEWER is ON (missing dependencies are an error) or AUTO (built when GLFW 3, Debian's
# libimgui-dev and libepoxy are all found).

file(GLOB ll_viewer_core_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(ll_viewer_core STATIC ${ll_viewer_core_src})
add_library(ll::viewer_core ALIAS ll_viewer_core)
target_link_libraries(ll_viewer_core PUBLIC ll::scene ll::io ll::transfer ll::lens ll::render_cpu ll::controller
                                            ll::gesture ll::video CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)

string(TOUPPER "${LAYERLENS_VIEWER}" ll_viewer_mode)
if(NOT ll_viewer_mode MATCHES "^(ON|OFF|AUTO)$")
  message(FATAL_ERROR "LAYERLENS_VIEWER must be ON, OFF or AUTO (got '${LAYERLENS_VIEWER}')")
endif()
if(ll_viewer_mode STREQUAL "OFF")
  message(STATUS "LayerLens viewer: off (LAYERLENS_VIEWER=OFF)")
  return()
endif()

# Debian's libimgui-dev ships the library (libimgui.a, pkg-config "imgui", which also pulls
# stb) but only the *sources* of the platform/renderer backends; we compile the two we use.
set(LAYERLENS_IMGUI_BACKENDS "/usr/share/doc/libimgui-dev/examples/backends"
    CACHE PATH "Folder with imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp")
find_package(glfw3 3.3 QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LL_IMGUI QUIET IMPORTED_TARGET imgui)
  pkg_check_modules(LL_EPOXY QUIET IMPORTED_TARGET epoxy)
endif()
set(ll_viewer_missing "")
if(NOT glfw3_FOUND)
  list(APPEND ll_viewer_missing "GLFW 3 (libglfw3-dev)")
endif()
if(NOT LL_IMGUI_FOUND)
  list(APPEND ll_viewer_missing "Dear ImGui (libimgui-dev, pkg-config imgui)")
endif()
if(NOT LL_EPOXY_FOUND)
  list(APPEND ll_viewer_missing "libepoxy (libepoxy-dev)")
endif()
if(NOT EXISTS "${LAYERLENS_IMGUI_BACKENDS}/imgui_impl_glfw.cpp"
   OR NOT EXISTS "${LAYERLENS_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp")
  list(APPEND ll_viewer_missing "ImGui backend sources in ${LAYERLENS_IMGUI_BACKENDS}")
endif()
if(ll_viewer_missing)
  list(JOIN ll_viewer_missing ", " ll_viewer_missing_text)
  if(ll_viewer_mode STREQUAL "ON")
    message(FATAL_ERROR "LAYERLENS_VIEWER=ON but missing: ${ll_viewer_missing_text}")
  endif()
  message(STATUS "LayerLens viewer: not built (missing ${ll_viewer_missing_text})")
  return()
endif()
message(STATUS "LayerLens viewer: building layerlens-viewer")

# The two backends, compiled against epoxy (one GL loader for the whole program instead of the
# backend's private gl3w copy). Third-party code: no project warning flags.
add_library(ll_imgui_backends STATIC
  ${LAYERLENS_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${LAYERLENS_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(ll_imgui_backends SYSTEM PUBLIC /usr/include/imgui/backends)
target_compile_definitions(ll_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(ll_imgui_backends PRIVATE -w -include epoxy/gl.h)
target_link_libraries(ll_imgui_backends PUBLIC PkgConfig::LL_IMGUI PkgConfig::LL_EPOXY glfw)

file(GLOB ll_viewer_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(layerlens-viewer ${ll_viewer_src})
target_link_libraries(layerlens-viewer PRIVATE ll_viewer_core ll_imgui_backends)
# Next to the `layerlens` binary, where `layerlens view` looks for it.
set_target_properties(layerlens-viewer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${LAYERLENS_BUILD_BIN})
add_dependencies(layerlens-viewer ll_presets)
install(TARGETS layerlens-viewer RUNTIME DESTINATION bin)
