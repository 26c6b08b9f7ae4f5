# The Python package `layerlens` (issue 17, docs/python.md): a pybind11 extension over the same
# static libraries as the CLI (built with -fPIC), the pure-Python modules, the .pyi stubs and the
# presets, assembled in <build>/python/layerlens so that PYTHONPATH=<build>/python imports it.
# LAYERLENS_PYTHON = ON (pybind11 and the Python headers must be found), AUTO (on when they are).
string(TOUPPER "${LAYERLENS_PYTHON}" _ll_py_mode)
set(_ll_py_required)
if(_ll_py_mode MATCHES "^(ON|TRUE|YES|1)$")
  set(_ll_py_required REQUIRED)
endif()

# Debian's interpreter carries numpy and nibabel (python3-numpy, python3-nibabel); a `python3`
# earlier on PATH (pyenv, a venv) may not. Pass -DPython3_EXECUTABLE=... to build for another one.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the layerlens package")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module ${_ll_py_required})
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG ${_ll_py_required})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "LayerLens: Python package OFF (AUTO: pybind11 or the Python ${Python3_VERSION} headers not found)")
  set(LAYERLENS_HAVE_PYTHON OFF CACHE INTERNAL "The Python package is built")
  return()
endif()
message(STATUS "LayerLens: Python package ON (${Python3_EXECUTABLE}, Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")
set(LAYERLENS_HAVE_PYTHON ON CACHE INTERNAL "The Python package is built")

set(_ll_pkg ${PROJECT_BINARY_DIR}/python/layerlens)
pybind11_add_module(ll_python MODULE NO_EXTRAS
  src/module.cpp src/volume_py.cpp src/transfer_py.cpp src/render_py.cpp src/mri_py.cpp src/gesture_py.cpp)
set_target_properties(ll_python PROPERTIES OUTPUT_NAME _layerlens LIBRARY_OUTPUT_DIRECTORY ${_ll_pkg})
target_link_libraries(ll_python PRIVATE ll::scene ll::io ll::transfer ll::lens ll::render_cpu ll::mri ll::gesture
                                        nlohmann_json::nlohmann_json)
target_compile_definitions(ll_python PRIVATE LAYERLENS_VERSION_STRING="${PROJECT_VERSION}")

# The pure-Python part and the presets are copied next to the extension at build time.
file(GLOB _ll_py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/layerlens/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/layerlens/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/layerlens/py.typed)
set(_ll_py_outputs)
foreach(f ${_ll_py_files})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${_ll_pkg}/${n} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${_ll_pkg}/${n}
                     DEPENDS ${f} VERBATIM)
  list(APPEND _ll_py_outputs ${_ll_pkg}/${n})
endforeach()
add_custom_target(ll_python_files ALL DEPENDS ${_ll_py_outputs}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/presets ${_ll_pkg}/presets
  COMMENT "python/layerlens: modules, stubs, presets")
add_dependencies(ll_python ll_python_files)

# cmake --install: into the interpreter's kind of site folder under the prefix (Debian:
# lib/python3.X/dist-packages, on sys.path for /usr/local); override with LAYERLENS_PYTHON_INSTALL_DIR.
get_filename_component(_ll_site_kind "${Python3_SITEARCH}" NAME)
if(NOT _ll_site_kind MATCHES "^(dist|site)-packages$")
  set(_ll_site_kind site-packages)
endif()
set(LAYERLENS_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_ll_site_kind}"
    CACHE STRING "Install folder of the layerlens Python package (relative: under CMAKE_INSTALL_PREFIX)")
install(TARGETS ll_python LIBRARY DESTINATION ${LAYERLENS_PYTHON_INSTALL_DIR}/layerlens COMPONENT python)
install(FILES ${_ll_py_files} DESTINATION ${LAYERLENS_PYTHON_INSTALL_DIR}/layerlens COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/presets/ DESTINATION ${LAYERLENS_PYTHON_INSTALL_DIR}/layerlens/presets
        COMPONENT python)
