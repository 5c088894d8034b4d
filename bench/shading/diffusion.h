#pragma once
// The diffusion-curve baseline (Orzan et al. 2008, first order): colours
// given as Dirichlet constraints on the pixels along both sides of every
// curve, harmonic (Laplace) elsewhere, reflecting (Neumann) image borders.
// Solved by full multigrid (coarse constraints: the mean of the fine ones),
// then V(2,2) cycles of red-black Gauss-Seidel on the
// 5-point Laplacian, restriction by summing 2x2 residuals, bilinear
// prolongation, a coarse cell fixed when any of its children is; checked
// against a direct sparse solve (Eigen SimplicialLDLT) on small sizes.
#include <cstdint>
#include <vector>

namespace surf2d::bench {

struct DiffusionProblem {
  int width = 0, height = 0;
  std::vector<float> value;    ///< width * height * 3: the constraint colours (others ignored)
  std::vector<std::uint8_t> fixed;  ///< width * height: 1 where the colour is given
};

struct DiffusionResult {
  std::vector<float> color;  ///< width * height * 3
  int cycles = 0;
  double residual = 0;  ///< final L2 residual / initial
};

/// Full multigrid, then V-cycles until the residual is `tolerance` times the
/// residual of the constraints' mean everywhere else (or `max_cycles`). `threads`:
/// core/parallel.h, over rows (the same result as serial: red-black sweeps are order-free).
DiffusionResult solve_multigrid(const DiffusionProblem& p, double tolerance = 1e-6, int max_cycles = 60,
                                int threads = 0);

/// The same linear system solved directly (small problems only).
DiffusionResult solve_direct(const DiffusionProblem& p);

}  // namespace surf2d::bench
