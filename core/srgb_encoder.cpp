#include "core/srgb_encoder.h"

#include <cmath>

#include "core/color_constants.h"

namespace surf2d {

SrgbEncoder::SrgbEncoder(ColorSpace space) : space_(space) {
  for (int i = 0; i <= kTable; ++i) {
    const double t = static_cast<double>(i) / kTable;
    table_[i] = static_cast<float>(linear_to_srgb(t * t));
  }
  table_[kTable + 1] = table_[kTable];
  // lab_to_linear(L, a, b) = M * W * (finv(fx), finv(fy), finv(fz)): the
  // XYZ -> linear matrix with the white point folded into its columns.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) n_[i][j] = static_cast<float>(color::kXyzToLinear.m[i][j] * color::kWhite[j]);
}

}  // namespace surf2d
