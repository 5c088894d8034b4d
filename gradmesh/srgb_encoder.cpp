#include "gradmesh/detail/srgb_encoder.h"

#include <cmath>

namespace surf2d::detail {

SrgbEncoder::SrgbEncoder(ColorSpace space) : space_(space) {
  for (int i = 0; i <= kTable; ++i) {
    const double t = static_cast<double>(i) / kTable;
    table_[i] = static_cast<float>(linear_to_srgb(t * t));
  }
  table_[kTable + 1] = table_[kTable];
  // lab_to_linear(L, a, b) = N * (finv(fx), finv(fy), finv(fz)) with
  // fy = (L + 16) / 116, fx = fy + a / 500, fz = fy - b / 200, finv(t) = t^3
  // above 6/29. Three probes above that threshold recover N.
  const double g[3][3] = {{0.9, 0.6, 0.6}, {0.6, 0.9, 0.6}, {0.6, 0.6, 0.9}};  // (fx, fy, fz) per probe
  double q[3][3], r[3][3];  // q[k][probe], r[channel][probe]
  for (int p = 0; p < 3; ++p) {
    const double fx = g[p][0], fy = g[p][1], fz = g[p][2];
    const std::array<double, 3> rgb = lab_to_linear({116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)});
    for (int k = 0; k < 3; ++k) q[k][p] = g[p][k] * g[p][k] * g[p][k], r[k][p] = rgb[k];
  }
  // N = R Q^-1.
  const double det = q[0][0] * (q[1][1] * q[2][2] - q[1][2] * q[2][1]) -
                     q[0][1] * (q[1][0] * q[2][2] - q[1][2] * q[2][0]) +
                     q[0][2] * (q[1][0] * q[2][1] - q[1][1] * q[2][0]);
  double inv[3][3];
  inv[0][0] = (q[1][1] * q[2][2] - q[1][2] * q[2][1]) / det;
  inv[0][1] = (q[0][2] * q[2][1] - q[0][1] * q[2][2]) / det;
  inv[0][2] = (q[0][1] * q[1][2] - q[0][2] * q[1][1]) / det;
  inv[1][0] = (q[1][2] * q[2][0] - q[1][0] * q[2][2]) / det;
  inv[1][1] = (q[0][0] * q[2][2] - q[0][2] * q[2][0]) / det;
  inv[1][2] = (q[0][2] * q[1][0] - q[0][0] * q[1][2]) / det;
  inv[2][0] = (q[1][0] * q[2][1] - q[1][1] * q[2][0]) / det;
  inv[2][1] = (q[0][1] * q[2][0] - q[0][0] * q[2][1]) / det;
  inv[2][2] = (q[0][0] * q[1][1] - q[0][1] * q[1][0]) / det;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += r[i][k] * inv[k][j];
      n_[i][j] = static_cast<float>(s);
    }
}


}  // namespace surf2d::detail
