# The package.consumer test (examples/CMakeLists.txt): install the build tree into a scratch
# prefix, check the layout, build this consumer against the installed CMake package (plus a file
# that includes every installed header), and render the shared head CT with it and with the
# installed `layerlens`, both run from outside the build tree.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... -DCXX=... [-DLAUNCHER=ccache] -P check_package.cmake
foreach(v BUILD_DIR SOURCE_DIR WORK CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_package.cmake: -D${v}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${WORK})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(f bin/layerlens share/layerlens/presets/ct-head.json include/layerlens/core/version.hpp
          include/layerlens/io/volume_io.hpp include/layerlens/render/cpu/cpu_renderer.hpp
          lib/cmake/LayerLens/LayerLensConfig.cmake lib/cmake/LayerLens/LayerLensTargets.cmake
          lib/liblayerlens_io.a)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "installed tree lacks ${f}")
  endif()
endforeach()
foreach(f include/layerlens/io/itk_support.hpp include/layerlens/render/cpu/tiles_impl.hpp)
  if(EXISTS ${prefix}/${f})
    message(FATAL_ERROR "installed tree holds the internal header ${f}")
  endif()
endforeach()
if(EXISTS ${BUILD_DIR}/share/man/man1/layerlens.1 AND NOT EXISTS ${prefix}/share/man/man1/layerlens.1.gz)
  message(FATAL_ERROR "installed tree lacks share/man/man1/layerlens.1.gz")
endif()

set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configuring the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK}/build -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} ${launcher}
    -DCMAKE_PREFIX_PATH=${prefix} -DLAYERLENS_CONSUMER_ALL_HEADERS=ON)
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK}/build)
message(STATUS "consumer built against ${prefix}")

# The installed layerlens finds its presets relative to itself (bin/../share/layerlens/presets).
run("installed layerlens tf show ct-head" ${prefix}/bin/layerlens tf show ct-head)

set(ct $ENV{LAYERLENS_DATA}/ct/invesalius_cranium0051_head_ct_hu.nii.gz)
if("$ENV{LAYERLENS_DATA}" STREQUAL "" OR NOT EXISTS ${ct})
  message(STATUS "SKIP rendering: the shared head CT is missing (${ct}); set LAYERLENS_DATA")
  return()
endif()

function(check_png png)
  file(READ ${png} magic LIMIT 8 HEX)
  if(NOT magic STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${png} is not a PNG (starts with ${magic})")
  endif()
  file(SIZE ${png} size)
  if(size LESS 10000)
    message(FATAL_ERROR "${png} is only ${size} bytes: an empty frame?")
  endif()
endfunction()

run("render_png" ${CMAKE_COMMAND} -E env LAYERLENS_PRESETS=${prefix}/share/layerlens/presets
    ${WORK}/build/render_png ${ct} ct-head ${WORK}/consumer.png 256)
message(STATUS "${run_out}")
if(NOT run_out MATCHES "wrote .* 256x256 covered=([0-9]+)")
  message(FATAL_ERROR "render_png printed no 'covered=' count: ${run_out}")
endif()
# The head covers about a fifth of an anterior 256x256 frame at zoom 1 (13364 pixels with
# ct-head). The renderer's own tests check the picture; this checks that the installed
# libraries render at all.
if(CMAKE_MATCH_1 LESS 8000 OR CMAKE_MATCH_1 GREATER 60000)
  message(FATAL_ERROR "render_png covered ${CMAKE_MATCH_1} of 65536 pixels, expected 8000..60000")
endif()
check_png(${WORK}/consumer.png)

run("installed layerlens render" ${prefix}/bin/layerlens render ${ct} -o ${WORK}/layerlens.png --tf ct-head --size 256x256)
check_png(${WORK}/layerlens.png)
message(STATUS "package check passed")
