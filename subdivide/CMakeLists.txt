find_package(Eigen3 REQUIRED NO_MODULE)

surf2d_library(subdivide
  SOURCES
    level.cpp
    refine_quad.cpp
    refine_ternary.cpp
    rules.cpp
    stencils.cpp
    weights.cpp
    ternary_rules.cpp
    binary_rules.cpp
    evaluate.cpp
    limit.cpp
    refiner.cpp
    refiner_apply.cpp
    refiner_local.cpp
    refine.cpp
    fvar.cpp
    patches.cpp
    tessellate.cpp
    tessellate_rates.cpp
    detail/neighbourhood.cpp
    detail/catmark_output.cpp
  PUBLIC_DEPS surf2d::halfedge
  PRIVATE_DEPS TBB::tbb)
# Eigen is header-only and used only inside refiner.cpp and refiner_apply.cpp
# (limit projection solve, subdivide/detail/control_solve.h).
target_include_directories(surf2d_subdivide PRIVATE $<BUILD_INTERFACE:${EIGEN3_INCLUDE_DIR}>)
