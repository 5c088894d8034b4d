# surf2d_bench_strokes: chapter 8's stroke-driven pipeline on a 1 MP photo
# with one edge stroke, against the automatic chapter 7 pipeline on the same
# photo in the same run, and the issue #16 target (one new stroke <= 100 ms).
if(NOT TARGET surf2d_strokes)
  message(STATUS "bench/strokes: surf2d_strokes not built, skipping surf2d_bench_strokes")
  return()
endif()
add_executable(surf2d_bench_strokes strokes_bench.cpp)
target_link_libraries(surf2d_bench_strokes PRIVATE surf2d_strokes TBB::tbb)
target_include_directories(surf2d_bench_strokes PRIVATE ${PROJECT_SOURCE_DIR})
surf2d_warnings(surf2d_bench_strokes)

# surf2d_bench_shade_over: shading curves on a 1 MP photo with and without
# chapter 7's side correction, in the same run (strokes/shade_photo.h).
add_executable(surf2d_bench_shade_over shade_over_bench.cpp)
target_link_libraries(surf2d_bench_shade_over PRIVATE surf2d_strokes TBB::tbb)
target_include_directories(surf2d_bench_shade_over PRIVATE ${PROJECT_SOURCE_DIR})
surf2d_warnings(surf2d_bench_shade_over)
