find_package(GTest REQUIRED)
include(GoogleTest)

# Real scans are read through LAYERLENS_DATA (default: ../shared/data next to the checkout).
set(LAYERLENS_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with the shared test scans")

# OBJECT: every test links test_data.cpp itself (its static initialiser sets LAYERLENS_PRESETS).
add_library(ll_test_support OBJECT support/test_data.cpp)
target_include_directories(ll_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ll_test_support PUBLIC GTest::gtest GTest::gtest_main ll::core)
target_compile_definitions(ll_test_support PRIVATE
  LAYERLENS_DEFAULT_DATA="${LAYERLENS_DATA}"
  LAYERLENS_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  LAYERLENS_BIN_DIR="${PROJECT_BINARY_DIR}")

# ll_add_test(NAME SOURCES... LIBS ...): one executable per module, each TEST registered with ctest.
function(ll_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ll_test_support ${T_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LAYERLENS_BIN_DIR=${PROJECT_BINARY_DIR}" TIMEOUT 600)
endfunction()

file(GLOB ll_test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${ll_test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
