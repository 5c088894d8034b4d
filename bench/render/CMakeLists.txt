# surf2d_bench_render: adaptive rendering end to end against uniform
# refinement, Cairo's mesh pattern on the same patches, and PNG encoders.
if(NOT TARGET surf2d_gradmesh)
  message(STATUS "bench/render: surf2d_gradmesh not built, skipping surf2d_bench_render")
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(SURF2D_BENCH_CAIRO REQUIRED IMPORTED_TARGET cairo)
add_executable(surf2d_bench_render render_bench.cpp)
target_link_libraries(surf2d_bench_render PRIVATE surf2d::gradmesh surf2d_bench_common surf2d_test_meshes
                      PkgConfig::SURF2D_BENCH_CAIRO PNG::PNG TBB::tbb)
surf2d_warnings(surf2d_bench_render)
