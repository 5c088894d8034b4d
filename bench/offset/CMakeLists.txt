# surf2d_bench_offset: make_control_meshes on one open curve of 500-5000
# control points (Solutions 1 and 2) and on the 9-point nearly straight
# fuzz regression vs the same curve bent; growth ratios with PASS/MISS.
if(NOT TARGET surf2d_offset)
  message(STATUS "bench/offset: surf2d_offset not built, skipping surf2d_bench_offset")
  return()
endif()
add_executable(surf2d_bench_offset offset_bench.cpp)
target_link_libraries(surf2d_bench_offset PRIVATE surf2d_offset surf2d_bench_common)
target_include_directories(surf2d_bench_offset PRIVATE ${PROJECT_SOURCE_DIR})
surf2d_warnings(surf2d_bench_offset)
