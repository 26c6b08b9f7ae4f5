# ll::video: MP4 movies (turntables, replayed gesture sessions) with Debian's FFmpeg libraries
# (libavcodec-dev libavformat-dev libswscale-dev libavutil-dev), found with pkg-config.
# Optional: without them the library still builds and says the movie option is unavailable.
add_library(ll_video movie.cpp)
add_library(ll::video ALIAS ll_video)
target_link_libraries(ll_video PUBLIC ll::core)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LL_FFMPEG QUIET IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
endif()
if(LL_FFMPEG_FOUND)
  message(STATUS "LayerLens movies: FFmpeg ${LL_FFMPEG_libavcodec_VERSION} (libavcodec)")
  target_link_libraries(ll_video PRIVATE PkgConfig::LL_FFMPEG)
  target_compile_definitions(ll_video PRIVATE LAYERLENS_HAVE_FFMPEG=1)
else()
  message(STATUS "LayerLens movies: off (no libavcodec/libavformat/libswscale/libavutil via pkg-config)")
endif()
