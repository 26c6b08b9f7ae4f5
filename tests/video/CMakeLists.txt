# Movies: write MP4s with ll::video and read them back with the same FFmpeg libraries; and
# `layerlens render --movie`.
ll_add_test(test_video SOURCES test_movie.cpp LIBS ll::video ll::io)
add_dependencies(test_video layerlens)
