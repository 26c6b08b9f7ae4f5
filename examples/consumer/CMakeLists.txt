# A program outside the LayerLens tree, built against the installed package:
#   cmake --install build --prefix /tmp/ll
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/ll && cmake --build /tmp/consumer
#   LAYERLENS_PRESETS=/tmp/ll/share/layerlens/presets /tmp/consumer/render_png CT.nii.gz ct-head ct.png
# (or against the Debian package layerlens-dev, with no CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.25)
project(LayerLensConsumer LANGUAGES CXX)

find_package(LayerLens 0.1 REQUIRED)

add_executable(render_png render_png.cpp)
target_link_libraries(render_png PRIVATE LayerLens::io LayerLens::transfer LayerLens::render)

# Every installed header compiles on its own include path (no header needs a source-tree file
# or a third-party header the package does not find): one file that includes them all.
option(LAYERLENS_CONSUMER_ALL_HEADERS "Also compile a file that includes every installed header" OFF)
if(LAYERLENS_CONSUMER_ALL_HEADERS)
  file(GLOB_RECURSE headers RELATIVE ${LayerLens_INCLUDE_DIR} ${LayerLens_INCLUDE_DIR}/*.hpp)
  list(SORT headers)
  set(text "// Generated: every header of the installed LayerLens package.\n")
  foreach(h ${headers})
    string(APPEND text "#include \"${h}\"\n")
  endforeach()
  string(APPEND text "int main() { return 0; }\n")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp "${text}")
  list(LENGTH headers n)
  message(STATUS "all_headers.cpp: ${n} installed headers")
  add_executable(all_headers ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
  target_link_libraries(all_headers PRIVATE LayerLens::core LayerLens::io LayerLens::transfer LayerLens::lens
                                            LayerLens::render LayerLens::mri LayerLens::gesture)
endif()
