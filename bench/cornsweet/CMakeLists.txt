# surf2d_bench_cornsweet: the Cornsweet pipeline end to end on Debian's
# photographs (per-stage times, s/MP, peak memory) and the three baselines on
# the same images in the same run, with the measures and the issue #15 checks.
if(NOT TARGET surf2d_cornsweet)
  message(STATUS "bench/cornsweet: surf2d_cornsweet not built, skipping surf2d_bench_cornsweet")
  return()
endif()
add_executable(surf2d_bench_cornsweet cornsweet_bench.cpp)
target_link_libraries(surf2d_bench_cornsweet PRIVATE surf2d_cornsweet TBB::tbb)
target_include_directories(surf2d_bench_cornsweet PRIVATE ${PROJECT_SOURCE_DIR})
surf2d_warnings(surf2d_bench_cornsweet)
