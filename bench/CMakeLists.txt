# bench/: surf2d_bench, one program that times our subdivision, colour-only
# re-evaluation and rasterisation against OpenMesh and CGAL on the same meshes.
# Each peer lives in its own .cpp (they compile slowly); our parts are built
# only when the module targets they need exist.
find_package(CGAL QUIET)

# The timing harness (only halfedge/mesh.h, header-only use).
add_library(surf2d_bench_common STATIC harness.cpp)
target_include_directories(surf2d_bench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
surf2d_warnings(surf2d_bench_common)

add_library(surf2d_bench_peers STATIC peer_openmesh.cpp)
target_link_libraries(surf2d_bench_peers PUBLIC surf2d_bench_common PRIVATE OpenMeshCore OpenMeshTools)
target_compile_definitions(surf2d_bench_peers PUBLIC SURF2D_BENCH_HAVE_OPENMESH=1)
if(CGAL_FOUND)
  target_sources(surf2d_bench_peers PRIVATE peer_cgal_surface_mesh.cpp peer_cgal_polyhedron.cpp)
  target_link_libraries(surf2d_bench_peers PRIVATE CGAL::CGAL)
  target_compile_definitions(surf2d_bench_peers PUBLIC SURF2D_BENCH_HAVE_CGAL=1)
else()
  message(STATUS "bench: CGAL not found, surf2d_bench runs without the CGAL peers")
endif()

# The benchmark meshes come from the test mesh library (tests/meshes/).
if(NOT TARGET surf2d_test_meshes)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/meshes ${PROJECT_BINARY_DIR}/tests/meshes)
endif()

add_executable(surf2d_bench subdivision_bench.cpp)
target_link_libraries(surf2d_bench PRIVATE surf2d_bench_peers surf2d_bench_common surf2d_test_meshes TBB::tbb)
surf2d_warnings(surf2d_bench)
if(TARGET surf2d_subdivide)
  target_link_libraries(surf2d_bench PRIVATE surf2d_subdivide)
  target_compile_definitions(surf2d_bench PRIVATE SURF2D_BENCH_HAVE_SUBDIVIDE=1)
else()
  message(STATUS "bench: surf2d_subdivide not built yet, surf2d_bench times the peers only")
endif()
if(TARGET surf2d_edits)
  target_link_libraries(surf2d_bench PRIVATE surf2d_edits)
  target_compile_definitions(surf2d_bench PRIVATE SURF2D_BENCH_HAVE_EDITS=1)
else()
  message(STATUS "bench: surf2d_edits not built yet, surf2d_bench skips the edit-update phase")
endif()
if(TARGET surf2d_gradmesh)
  target_link_libraries(surf2d_bench PRIVATE surf2d_gradmesh)
  target_compile_definitions(surf2d_bench PRIVATE SURF2D_BENCH_HAVE_GRADMESH=1)
else()
  message(STATUS "bench: surf2d_gradmesh not built yet, surf2d_bench skips rasterisation")
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/distance/CMakeLists.txt)
  add_subdirectory(distance)
endif()
if(TARGET surf2d_shading)
  add_subdirectory(shading)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cornsweet/CMakeLists.txt)
  add_subdirectory(cornsweet)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/strokes/CMakeLists.txt)
  add_subdirectory(strokes)
endif()

# The viewer's frame after an edit on a 10k-face mesh (under xvfb-run).
find_program(SURF2D_BENCH_XVFB_RUN xvfb-run)
if(TARGET surf2d-view AND TARGET surf2d_edits AND SURF2D_BENCH_XVFB_RUN)
  add_executable(surf2d_bench_viewer viewer/frame_bench.cpp)
  target_link_libraries(surf2d_bench_viewer PRIVATE surf2d_edits surf2d_test_meshes)
  surf2d_warnings(surf2d_bench_viewer)
  target_compile_definitions(surf2d_bench_viewer PRIVATE
    SURF2D_VIEW_EXE="$<TARGET_FILE:surf2d-view>" SURF2D_XVFB_RUN="${SURF2D_BENCH_XVFB_RUN}")
  add_dependencies(surf2d_bench_viewer surf2d-view)
endif()
