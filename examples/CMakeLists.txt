file(GLOB ll_example_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${ll_example_src})
  get_filename_component(n ${src} NAME_WE)
  add_executable(example_${n} ${src})
  target_link_libraries(example_${n} PRIVATE ll::io ll::transfer ll::render_cpu)
endforeach()

# consumer/ is a project of its own, built against the *installed* package (find_package): the
# package.consumer test installs this build into build/package-test/prefix and builds it there.
# Not in sanitizer builds (CI's second build; the Release build checks the package).
if(LAYERLENS_TESTS AND NOT LAYERLENS_SANITIZE)
  set(ll_consumer_launcher "")
  if(CMAKE_CXX_COMPILER_LAUNCHER)
    set(ll_consumer_launcher -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
  endif()
  add_test(NAME package.consumer
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
            -DWORK=${PROJECT_BINARY_DIR}/package-test -DCXX=${CMAKE_CXX_COMPILER} ${ll_consumer_launcher}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_package.cmake)
  set_tests_properties(package.consumer PROPERTIES LABELS package TIMEOUT 900
                       SKIP_REGULAR_EXPRESSION "SKIP rendering")
endif()
