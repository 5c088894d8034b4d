find_package(GTest REQUIRED)
include(GoogleTest)

# surf2d_test(NAME SOURCES... LIBS... [ENVIRONMENT VAR=VALUE]) — one GoogleTest
# executable, registered with ctest (ENVIRONMENT: set for each of its tests).
function(surf2d_test name)
  cmake_parse_arguments(ARG "" "ENVIRONMENT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SURF2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SURF2D_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(ARG_ENVIRONMENT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT "${ARG_ENVIRONMENT}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endif()
endfunction()

# Every tests/NAME/ with a CMakeLists.txt is added. A folder named after a
# module (tests/halfedge, tests/subdivide, ...) only once that module's
# library target exists; other folders guard themselves with if(TARGET ...).
set(modules core halfedge svg distance offset subdivide gradmesh edits shading photo cornsweet strokes interchange)
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    if(child IN_LIST modules AND NOT TARGET surf2d_${child})
      continue()
    endif()
    add_subdirectory(${child})
  endif()
endforeach()
