// The dense labelled EDT's public face (distance_field.h): DistanceField,
// the checks of the input, and the working grid grown to cover segments
// outside the raster. The algorithm itself is in edt_bands.cpp, its kernels
// in edt_scalar.cpp / edt_avx2.cpp / edt_avx512.cpp (see detail/edt.h).
#include "distance/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"
#include "distance/detail/edt.h"

namespace surf2d::distance {

using detail::kInf;

namespace {

void check_grid(const Grid& grid, const char* fn) {
  if (grid.width <= 0 || grid.height <= 0 || !(grid.pixel > 0) || !std::isfinite(grid.pixel) ||
      !std::isfinite(grid.origin.x) || !std::isfinite(grid.origin.y))
    throw ArgumentError(std::string(fn) + ": grid must have width, height >= 1 and a finite pixel size > 0 (got " +
                        std::to_string(grid.width) + " x " + std::to_string(grid.height) + ", pixel " +
                        std::to_string(grid.pixel) + ")");
  if (double(grid.width) * grid.height > 2.0e9 || grid.width > (1 << 24) || grid.height > (1 << 24))
    throw ArgumentError(std::string(fn) + ": grid of " + std::to_string(grid.width) + " x " +
                        std::to_string(grid.height) + " pixels is too large for a dense field; use SparseDistanceField");
}

}  // namespace

Grid grid_covering(const Box2& box, double pixel) {
  if (box.empty() || !(pixel > 0) || !std::isfinite(pixel))
    throw ArgumentError("grid_covering: need a non-empty box and a finite pixel size > 0");
  Grid g;
  g.origin = {box.x0, box.y0};
  g.pixel = pixel;
  g.width = std::max(1, int(std::ceil((box.x1 - box.x0) / pixel)));
  g.height = std::max(1, int(std::ceil((box.y1 - box.y0) / pixel)));
  return g;
}

DistanceField::DistanceField(Grid grid, std::vector<Segment> segments, std::vector<float> distance,
                             std::vector<std::int32_t> labels)
    : grid_(grid), segments_(std::move(segments)), distance_(std::move(distance)), labels_(std::move(labels)) {
  const std::size_t n = std::size_t(grid_.width) * std::size_t(grid_.height);
  if (distance_.size() != n || labels_.size() != n)
    throw ArgumentError("DistanceField: distance and label arrays must have width * height = " + std::to_string(n) +
                        " entries");
}

double DistanceField::far_distance() const { return std::numeric_limits<double>::infinity(); }

int DistanceField::label(Vec2 p) const {
  const Box2 b = grid_.box();
  if (!(p.x >= b.x0 && p.x <= b.x1 && p.y >= b.y0 && p.y <= b.y1) || segments_.empty()) return -1;
  const double u = (p.x - grid_.origin.x) / grid_.pixel - 0.5, v = (p.y - grid_.origin.y) / grid_.pixel - 0.5;
  const int i0 = std::clamp(int(std::floor(u)), 0, grid_.width - 1), j0 = std::clamp(int(std::floor(v)), 0, grid_.height - 1);
  const int i1 = std::min(i0 + 1, grid_.width - 1), j1 = std::min(j0 + 1, grid_.height - 1);
  const int cand[4] = {label_at(i0, j0), label_at(i1, j0), label_at(i0, j1), label_at(i1, j1)};
  int best = -1;
  double bd = 0;
  for (int l : cand) {
    if (l < 0) continue;
    const Vec2 q = closest_point(segments_[l], p).point;
    const double d = dot(p - q, p - q);
    if (best < 0 || d < bd || (d == bd && l < best)) { best = l; bd = d; }
  }
  return best;
}

double DistanceField::interpolated_distance(Vec2 p) const {
  const double u = std::clamp((p.x - grid_.origin.x) / grid_.pixel - 0.5, 0.0, double(grid_.width - 1));
  const double v = std::clamp((p.y - grid_.origin.y) / grid_.pixel - 0.5, 0.0, double(grid_.height - 1));
  const int i0 = std::min(int(u), grid_.width - 1), j0 = std::min(int(v), grid_.height - 1);
  const int i1 = std::min(i0 + 1, grid_.width - 1), j1 = std::min(j0 + 1, grid_.height - 1);
  const double fu = u - i0, fv = v - j0;
  return (1 - fv) * ((1 - fu) * distance_at(i0, j0) + fu * distance_at(i1, j0)) +
         fv * ((1 - fu) * distance_at(i0, j1) + fu * distance_at(i1, j1));
}

void distance_transform_into(DistanceField& field, const Grid& grid, std::vector<Segment> segments,
                             const EdtOptions& options) {
  check_grid(grid, "distance_transform");
  check_threads(options.threads, "distance_transform: EdtOptions::threads");
  validate_segments(segments);
  if (!(options.seed_radius >= 0.7071067811865476) || !std::isfinite(options.seed_radius))
    throw ArgumentError("distance_transform: seed_radius must be >= sqrt(2)/2 pixels (got " +
                        std::to_string(options.seed_radius) + ")");
  // Take the arrays out (reused when their size fits); `field` stays empty until done.
  const std::size_t N = std::size_t(grid.width) * std::size_t(grid.height);
  std::vector<float> dist = std::move(field.distance_);
  std::vector<std::int32_t> lab = std::move(field.labels_);
  field = DistanceField();
  if (dist.size() != N) dist = std::vector<float>();
  if (lab.size() != N) lab = std::vector<std::int32_t>();
  if (segments.empty()) {
    if (dist.empty()) dist = detail::big_vector<float>(N, kInf);
    else std::fill(dist.begin(), dist.end(), kInf);
    if (lab.empty()) lab = detail::big_vector<std::int32_t>(N, -1);
    else std::fill(lab.begin(), lab.end(), -1);
    field = DistanceField(grid, std::move(segments), std::move(dist), std::move(lab));
    return;
  }
  // Segments reaching outside the grid: their nearest points may be off-grid, so
  // work on the grid grown to cover them (plus the seed radius), and write only
  // the original grid's window.
  Box2 all = grid.box();
  {
    // (Plain comparisons: Box2::add's fmin/fmax calls cost more than the rest of the setup.)
    double x0 = all.x0, y0 = all.y0, x1 = all.x1, y1 = all.y1;
    for (const Segment& s : segments) {
      x0 = s.a.x < x0 ? s.a.x : x0;
      x0 = s.b.x < x0 ? s.b.x : x0;
      y0 = s.a.y < y0 ? s.a.y : y0;
      y0 = s.b.y < y0 ? s.b.y : y0;
      x1 = s.a.x > x1 ? s.a.x : x1;
      x1 = s.b.x > x1 ? s.b.x : x1;
      y1 = s.a.y > y1 ? s.a.y : y1;
      y1 = s.b.y > y1 ? s.b.y : y1;
    }
    all = {x0, y0, x1, y1};
  }
  const double m = options.seed_radius * grid.pixel;
  const Box2 gb = grid.box();
  const int gl = all.x0 < gb.x0 ? int(std::ceil((gb.x0 - all.x0 + m) / grid.pixel)) : 0;
  const int gr = all.x1 > gb.x1 ? int(std::ceil((all.x1 - gb.x1 + m) / grid.pixel)) : 0;
  const int gt = all.y0 < gb.y0 ? int(std::ceil((gb.y0 - all.y0 + m) / grid.pixel)) : 0;
  const int gbm = all.y1 > gb.y1 ? int(std::ceil((all.y1 - gb.y1 + m) / grid.pixel)) : 0;
  Grid work = grid;
  if (gl + gr + gt + gbm != 0) {
    work.origin = {grid.origin.x - gl * grid.pixel, grid.origin.y - gt * grid.pixel};
    work.width = grid.width + gl + gr;
    work.height = grid.height + gt + gbm;
    if (double(work.width) * work.height > 64.0 * grid.width * grid.height + 1e6)
      throw ArgumentError("distance_transform: the segments reach far outside the " + std::to_string(grid.width) +
                          " x " + std::to_string(grid.height) + " grid (covering them needs " +
                          std::to_string(work.width) + " x " + std::to_string(work.height) +
                          " pixels); enlarge the grid or drop far-away segments");
    check_grid(work, "distance_transform");
  }
  detail::OutWindow out{gl, gt, grid.width, grid.height, nullptr, nullptr};
  with_threads(options.threads, [&] { detail::transform_on(work, segments, options, out, dist, lab); });
  field = DistanceField(grid, std::move(segments), std::move(dist), std::move(lab));
}

DistanceField distance_transform(const Grid& grid, std::vector<Segment> segments, const EdtOptions& options) {
  DistanceField f;
  distance_transform_into(f, grid, std::move(segments), options);
  return f;
}

DistanceField distance_transform_brute_force(const Grid& grid, std::vector<Segment> segments) {
  check_grid(grid, "distance_transform_brute_force");
  validate_segments(segments);
  const std::size_t N = std::size_t(grid.width) * std::size_t(grid.height);
  std::vector<float> dist(N, kInf);
  std::vector<std::int32_t> lab(N, -1);
  for (int j = 0; j < grid.height; ++j)
    for (int i = 0; i < grid.width; ++i) {
      const Vec2 p = grid.centre(i, j);
      const int l = nearest_segment_brute_force(segments, p);
      if (l < 0) continue;
      lab[std::size_t(j) * grid.width + i] = l;
      dist[std::size_t(j) * grid.width + i] = float(segment_distance(segments[l], p));
    }
  return DistanceField(grid, std::move(segments), std::move(dist), std::move(lab));
}

}  // namespace surf2d::distance
