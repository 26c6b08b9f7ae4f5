# Install rules for the libraries, the exported CMake package (find_package(LayerLens)), the man
# page and CPack (a Debian package). docs/development.md "Packaging" describes the result.
#
# Install components:
#   runtime  bin/layerlens (+ layerlens-viewer), share/layerlens/presets, share/man/man1
#            (every install() without a COMPONENT: CMAKE_INSTALL_DEFAULT_COMPONENT_NAME)
#   dev      include/layerlens/<module>/*.hpp, lib/liblayerlens_<module>.a, lib/cmake/LayerLens
# CPack makes one .deb per component: layerlens_<version>_<arch>.deb and layerlens-dev_....deb.
#
# Exporting a library is one line in the top CMakeLists.txt, after add_subdirectory(src):
#   ll_export_library(ll_scene scene HEADERS scene)
# gives LayerLens::scene, installs src/scene/*.hpp under include/layerlens/scene and the library.
# A third-party package that an exported library links (PUBLIC, or PRIVATE: static libraries
# carry their private links to the consumer) must be found again by consumers:
#   ll_export_dependency(NIFTI)          -> find_dependency(NIFTI) in LayerLensConfig.cmake
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LAYERLENS_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/layerlens)
set(LAYERLENS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/LayerLens)
set(LAYERLENS_INSTALL_PRESETDIR ${CMAKE_INSTALL_DATADIR}/layerlens/presets)

# ll_export_library(<target> <export name> [HEADERS <folder under src/>...] [EXCLUDE <header>...])
#   EXCLUDE names headers (relative to src/, e.g. io/itk_support.hpp) that are internal to the
#   library: they include third-party headers that consumers do not get (ITK) or are compiled
#   only inside the library (per-ISA tile bodies). Every other header is public and must compile
#   from the install tree (the package.consumer test includes them all).
function(ll_export_library target name)
  cmake_parse_arguments(arg "" "" "HEADERS;EXCLUDE" ${ARGN})
  get_target_property(type ${target} TYPE)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    # liblayerlens_io.a rather than libll_io.a beside other packages' libraries in lib/.
    set_target_properties(${target} PROPERTIES OUTPUT_NAME layerlens_${name})
  endif()
  install(TARGETS ${target} EXPORT LayerLensTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  set(excluded "")
  foreach(e ${arg_EXCLUDE})
    list(APPEND excluded ${PROJECT_SOURCE_DIR}/src/${e})
  endforeach()
  foreach(dir ${arg_HEADERS})
    file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${dir}/*.hpp)
    if(excluded)
      list(REMOVE_ITEM headers ${excluded})
    endif()
    install(FILES ${headers} DESTINATION ${LAYERLENS_INSTALL_INCLUDEDIR}/${dir} COMPONENT dev)
    set_property(GLOBAL APPEND PROPERTY LAYERLENS_EXPORTED_HEADERS ${headers})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY LAYERLENS_EXPORTED_TARGETS ${name})
endfunction()

# ll_export_dependency(<find_dependency arguments>): one find_dependency() line in the config.
function(ll_export_dependency)
  list(JOIN ARGN " " line)
  set_property(GLOBAL APPEND PROPERTY LAYERLENS_EXPORTED_DEPENDENCIES "${line}")
endfunction()

# Writes the package files, the man page rule and CPack's configuration; call once, at the top
# level, after the ll_export_library() lines (a macro, for include(CPack)).
macro(ll_package_finish)
  get_property(_ll_deps GLOBAL PROPERTY LAYERLENS_EXPORTED_DEPENDENCIES)
  get_property(_ll_targets GLOBAL PROPERTY LAYERLENS_EXPORTED_TARGETS)
  set(LAYERLENS_FIND_DEPENDENCIES "")
  foreach(_ll_d ${_ll_deps})
    string(APPEND LAYERLENS_FIND_DEPENDENCIES "find_dependency(${_ll_d})\n")
  endforeach()
  list(JOIN _ll_targets " " LAYERLENS_EXPORTED_TARGET_NAMES)
  install(EXPORT LayerLensTargets NAMESPACE LayerLens:: DESTINATION ${LAYERLENS_INSTALL_CMAKEDIR} COMPONENT dev)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/LayerLensConfig.cmake.in
    ${PROJECT_BINARY_DIR}/generated/cmake/LayerLensConfig.cmake
    INSTALL_DESTINATION ${LAYERLENS_INSTALL_CMAKEDIR}
    PATH_VARS LAYERLENS_INSTALL_INCLUDEDIR LAYERLENS_INSTALL_PRESETDIR)
  # 0.x: a minor version may change the API.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/generated/cmake/LayerLensConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/generated/cmake/LayerLensConfig.cmake
                ${PROJECT_BINARY_DIR}/generated/cmake/LayerLensConfigVersion.cmake
          DESTINATION ${LAYERLENS_INSTALL_CMAKEDIR} COMPONENT dev)
  # The generated version header beside the sources' core/*.hpp.
  install(FILES ${PROJECT_BINARY_DIR}/generated/core/version.hpp
          DESTINATION ${LAYERLENS_INSTALL_INCLUDEDIR}/core COMPONENT dev)
  ll_man_page()
  ll_cpack()
endmacro()

# layerlens.1 from `layerlens --help` and every subcommand's --help (help2man), into the build
# tree's share/man/man1 (the install layout; `man -l build/share/man/man1/layerlens.1`), and
# installed gzipped (layerlens.1.gz).
function(ll_man_page)
  if(LAYERLENS_SANITIZE)
    # The sanitizer build is for tests, never packaged; its leak checker would fail the step.
    return()
  endif()
  find_program(LAYERLENS_HELP2MAN help2man)
  if(NOT LAYERLENS_HELP2MAN)
    message(STATUS "LayerLens: no man page (help2man not found; Debian package help2man)")
    return()
  endif()
  set(man ${PROJECT_BINARY_DIR}/share/man/man1/layerlens.1)
  add_custom_command(OUTPUT ${man} ${man}.gz
    COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${LAYERLENS_HELP2MAN} -DEXE=$<TARGET_FILE:layerlens>
            -DVERSION=${PROJECT_VERSION} -DOUT=${man} -P ${PROJECT_SOURCE_DIR}/cmake/make_man_page.cmake
    DEPENDS layerlens ${PROJECT_SOURCE_DIR}/cmake/make_man_page.cmake
    COMMENT "help2man -> share/man/man1/layerlens.1" VERBATIM)
  add_custom_target(ll_man_page ALL DEPENDS ${man} ${man}.gz)
  install(FILES ${man}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endfunction()

# A macro: include(CPack) writes CPackConfig.cmake from the variables of the calling scope.
macro(ll_cpack)
  set(CPACK_PACKAGE_NAME layerlens)
  set(CPACK_PACKAGE_VENDOR "LayerLens")
  set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
  set(LAYERLENS_PACKAGE_MAINTAINER "LayerLens developers <layerlens@localhost>"
      CACHE STRING "Maintainer field of the Debian packages")
  set(CPACK_PACKAGE_CONTACT "${LAYERLENS_PACKAGE_MAINTAINER}")
  set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${LAYERLENS_PACKAGE_MAINTAINER}")
  set(CPACK_GENERATOR DEB)
  set(CPACK_STRIP_FILES ON)  # executables only: install(TARGETS) never strips static libraries
  set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
  set(CPACK_PACKAGE_FILE_NAME layerlens-${PROJECT_VERSION})  # the non-component name; unused
  set(CPACK_DEB_COMPONENT_INSTALL ON)
  set(CPACK_COMPONENTS_ALL runtime dev)
  set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <name>_<version>_<arch>.deb
  set(CPACK_DEBIAN_PACKAGE_SECTION science)
  set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
  set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
  set(CPACK_COMPONENT_DEV_DEPENDS runtime)

  set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME layerlens)
  # Runtime dependencies from the executables' shared libraries (dpkg-shlibdeps, Debian
  # package dpkg-dev): ITK, GDCM, oneTBB, libpng, zlib, libarchive (+ GLFW, epoxy, GL: viewer).
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
  # The first line of a description is the package summary, the rest the extended text (no
  # CPACK_PACKAGE_DESCRIPTION_SUMMARY: CPack would put it before both packages' texts).
  string(CONCAT CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "inspect the tissue layers of head CT and brain MRI\n"
    "LayerLens reads head CT and brain MRI (NIfTI, NRRD, MetaImage, DICOM, RAW,\n"
    "InVesalius), turns a T1 MRI into a layered volume (skull strip, then CSF, grey\n"
    "and white matter, each in its own intensity band) and renders it with trapezoid\n"
    "transfer functions on a CPU ray caster, with a virtual lens that shows one chosen\n"
    "layer inside the lens and the whole head around it.\n"
    "This package holds the layerlens command, the desktop viewer where it was built,\n"
    "the transfer function presets and the man page.")

  set(CPACK_DEBIAN_DEV_PACKAGE_NAME layerlens-dev)
  set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
  # What find_package(LayerLens) finds again (LayerLensConfig.cmake's find_dependency lines).
  # libnifti2-dev: ll::io's NIfTI reader links nifti_clib (by library path: no CMake package).
  set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "cmake, libinsighttoolkit5-dev, libtbb-dev, nlohmann-json3-dev, libpng-dev, zlib1g-dev, libarchive-dev, libboost-dev, libnifti2-dev, libcli11-dev")
  string(CONCAT CPACK_COMPONENT_DEV_DESCRIPTION
    "LayerLens libraries: headers, static libraries and the CMake package\n"
    "find_package(LayerLens) gives LayerLens::core, ::io, ::transfer, ::lens,\n"
    "::render, ::mri and ::gesture: the readers, transfer functions, lens and CPU ray\n"
    "caster that the layerlens command is made of.")
  include(CPack)
endmacro()
