#pragma once
// Private: the Eigen factorisation behind catmull-clark's limit projection
// (Refiner::factor_control_limit()), shared by refiner.cpp and
// refiner_apply.cpp. Eigen stays out of the public headers.
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "subdivide/refiner.h"

namespace surf2d {

struct Refiner::ControlSolve {
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
};

}  // namespace surf2d
