#pragma once
// Float images for inspection: the depth image S and the flat image I.
// *.exr: 32-bit float channels (OpenEXR, ZIP compression), values as they
// are; *.png: 16-bit grey of one channel mapped linearly from [lo, hi] to
// [0, 1] (clamped). Written atomically (the previous file survives a failure).
#include <filesystem>
#include <string>
#include <vector>

namespace surf2d::shading {

struct FloatChannel {
  std::string name;          ///< EXR channel name ("S", "layer1.S")
  const float* data = nullptr;  ///< width * height values, rows from the top
};

/// Writes `channels` (EXR: all of them; PNG: the first, mapped from [lo, hi]).
/// Throws ArgumentError for another extension or no channel, IoError when
/// writing fails.
void write_float_image(const std::filesystem::path& path, int width, int height,
                       const std::vector<FloatChannel>& channels, double lo, double hi);

}  // namespace surf2d::shading
