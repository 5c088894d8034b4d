#pragma once
// The fast global smoother (Min, Choi, Lu, Ham, Sohn and Do 2014, "Fast
// global image smoothing based on weighted least squares"): edge-preserving
// smoothing that minimises a weighted-least-squares energy by alternating 1D
// solves along rows and columns (each a tridiagonal system, O(n)), with the
// smoothness weight lambda, lambda / 4, lambda / 16, ... in the T iterations
// (the schedule of OpenCV's implementation, not quite the paper's), and
// neighbour weights w = exp(-|g_p - g_q| / sigma) from the guide g
// (Euclidean over its channels).
//
// OpenCV contrib's ximgproc::fastGlobalSmootherFilter does the same; it is
// not used because libopencv_ximgproc drags in 146 shared libraries (GDAL,
// DNN, ...) whose relocation cost every surf2d process about 0.12 s of CPU
// at start-up.
#include <vector>

namespace surf2d::cornsweet {

/// Smooths `src` (width * height * src_channels floats, interleaved) guided by
/// `guide` (width * height * guide_channels floats) into `dst` (may be src).
/// Throws ArgumentError for empty images or bad parameters. O(pixels *
/// channels * iterations), rows and columns in parallel.
void fast_global_smoother(const std::vector<float>& guide, int guide_channels, const std::vector<float>& src,
                          int src_channels, std::vector<float>& dst, int width, int height, double lambda,
                          double sigma, int iterations = 3, bool parallel = true);

}  // namespace surf2d::cornsweet
