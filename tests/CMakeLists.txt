find_package(GTest REQUIRED)
include(GoogleTest)

# surf2d_test(NAME SOURCES... LIBS...) — one GoogleTest executable, registered with ctest.
function(surf2d_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SURF2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SURF2D_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(module halfedge distance offset subdivide gradmesh imaging apps viewer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND TARGET surf2d_${module})
    add_subdirectory(${module})
  elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND module STREQUAL "apps")
    add_subdirectory(${module})
  endif()
endforeach()
