#include "strokes/debug.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "photo/io.h"

namespace surf2d::strokes {

photo::Photo strokes_picture(const photo::Photo& in, const StrokeSet& set,
                             const std::vector<cornsweet::EdgeNetwork>& skeletons, const cornsweet::EdgeNetwork& network) {
  const int W = in.width, H = in.height;
  photo::Photo out = photo::make_photo(W, H, 3, 8);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float* p = in.pixel(x, y);
      float* q = out.pixel(x, y);
      for (int c = 0; c < 3; ++c) q[c] = 0.6f * p[in.color_channels() == 1 ? 0 : c];
    }
  auto tint = [&](std::size_t i, Color3 c, float a) {
    float* q = out.samples.data() + 3 * i;
    for (int k = 0; k < 3; ++k) q[k] = (1 - a) * q[k] + a * c[k];
  };
  for (const Stroke& s : set.strokes) {
    Color3 c{0, 1, 0};
    if (s.role == Role::Barrier) c = {1, 0, 0};
    if (s.role == Role::Texture) c = s.strength >= 0 ? Color3{1, 1, 1} : Color3{0, 0, 1};
    for (std::int32_t p : s.pixels) tint(static_cast<std::size_t>(p), c, 0.3f);
  }
  auto dot = [&](Vec2 v, Color3 c) {
    const int x = static_cast<int>(std::floor(v.x)), y = static_cast<int>(std::floor(v.y));
    if (x >= 0 && y >= 0 && x < W && y < H) tint(std::size_t(y) * W + x, c, 1);
  };
  auto polyline = [&](const std::vector<Vec2>& pts, Color3 c) {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Vec2 a = pts[i], b = pts[i + 1];
      const int n = std::max(1, static_cast<int>(std::ceil(2 * norm(b - a))));
      for (int k = 0; k <= n; ++k) dot(a + (double(k) / n) * (b - a), c);
    }
  };
  for (const auto& sk : skeletons)
    for (const auto& ch : sk.chains) polyline(ch.points, {0, 1, 1});
  for (const auto& ch : network.chains) polyline(ch.points, {1, 1, 0});
  for (const Vec2& j : network.junctions)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) dot(j + Vec2{double(dx), double(dy)}, {1, 0, 1});
  return out;
}

void write_stroke_debug(const std::filesystem::path& dir, const photo::Photo& input, const StrokeSet& set,
                        const std::vector<cornsweet::EdgeNetwork>& skeletons, const cornsweet::EdgeNetwork& network) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot create the debug directory (" + ec.message() + ")");
  photo::WriteOptions plain;
  plain.keep_metadata = false;
  photo::write_photo(strokes_picture(input, set, skeletons, network), dir / "strokes.png", plain);
}

}  // namespace surf2d::strokes
