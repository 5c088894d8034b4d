# surf2d_bench_interchange: vector export (PDF, PS) of a 10k-face mesh against
# Cairo's mesh pattern fed the same patches.
if(NOT TARGET surf2d_interchange)
  message(STATUS "bench/interchange: surf2d_interchange not built, skipping surf2d_bench_interchange")
  return()
endif()
add_executable(surf2d_bench_interchange interchange_bench.cpp cli_side_by_side.cpp)
target_link_libraries(surf2d_bench_interchange PRIVATE surf2d::interchange surf2d_bench_common surf2d_test_meshes TBB::tbb)
surf2d_warnings(surf2d_bench_interchange)
# --against OTHER_SURF2D runs this build's `surf2d convert` beside another's.
if(TARGET surf2d)
  target_compile_definitions(surf2d_bench_interchange PRIVATE SURF2D_EXE="$<TARGET_FILE:surf2d>")
  add_dependencies(surf2d_bench_interchange surf2d)
endif()
