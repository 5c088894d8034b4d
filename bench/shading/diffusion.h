#pragma once
// The diffusion-curve baseline (Orzan et al. 2008, first order): colours
// given as Dirichlet constraints on the pixels along both sides of every
// curve, harmonic (Laplace) elsewhere, reflecting (Neumann) image borders.
// Solved by multigrid: V(2,2) cycles of red-black Gauss-Seidel on the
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
  std::vector<float> colour;  ///< width * height * 3
  int cycles = 0;
  double residual = 0;  ///< final L2 residual / initial
};

/// Multigrid until the residual has fallen by `tolerance` (relative to the
/// start from the constraints' mean) or `max_cycles` V-cycles. `parallel`:
/// TBB over rows (the same result as serial: red-black sweeps are order-free).
DiffusionResult solve_multigrid(const DiffusionProblem& p, double tolerance = 1e-6, int max_cycles = 60,
                                bool parallel = true);

/// The same linear system solved directly (small problems only).
DiffusionResult solve_direct(const DiffusionProblem& p);

}  // namespace surf2d::bench
