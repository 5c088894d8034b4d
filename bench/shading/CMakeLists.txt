# surf2d_bench_shading: shading-curve frames (full and attribute-edit)
# against the diffusion-curve baseline (multigrid Laplace solve, checked
# against a direct sparse solve) on the same drawings.
find_package(Eigen3 REQUIRED NO_MODULE)
add_executable(surf2d_bench_shading shading_bench.cpp diffusion.cpp)
target_link_libraries(surf2d_bench_shading PRIVATE surf2d_shading TBB::tbb Eigen3::Eigen)
target_include_directories(surf2d_bench_shading PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
surf2d_warnings(surf2d_bench_shading)
if(SURF2D_BUILD_TESTS)
  # The baseline's check: multigrid against Eigen's direct solve on small sizes.
  add_test(NAME bench.shading_diffusion_verify COMMAND surf2d_bench_shading --verify-only)
endif()
