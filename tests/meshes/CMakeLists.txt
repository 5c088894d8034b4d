# tests/meshes/: the one library of test meshes (control meshes, refined
# meshes, scaled and translated copies), used by the test suites and the
# benchmarks. Headers are included as "tests/meshes/NAME.h".
if(TARGET surf2d_test_meshes)
  return()
endif()
add_library(surf2d_test_meshes STATIC ${CMAKE_CURRENT_LIST_DIR}/meshes.cpp)
target_include_directories(surf2d_test_meshes PUBLIC ${PROJECT_SOURCE_DIR})
# refined.h and transform.h use subdivide/refine.h's RefinedMesh (header only).
target_link_libraries(surf2d_test_meshes PUBLIC surf2d_halfedge)
surf2d_warnings(surf2d_test_meshes)
