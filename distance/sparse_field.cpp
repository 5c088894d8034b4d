// The only translation unit that includes OpenVDB.
#include "distance/sparse_field.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>

#include "core/errors.h"
#include "core/parallel.h"
#include "distance/distance_field.h"

namespace surf2d::distance {

namespace {

std::once_flag g_vdb_init;

// Clip of segment s to box; false if it misses the box.
bool clip_to(const Box2& b, Segment& s) { return clip_to_box(b, s.a, s.b); }

}  // namespace

struct SparseDistanceField::Impl {
  std::vector<Segment> segments;
  SparseFieldOptions opt;
  Box2 bounds;
  openvdb::FloatGrid::Ptr dist;
  openvdb::Int32Grid::Ptr labels;
};

SparseDistanceField::SparseDistanceField(std::vector<Segment> segments, const SparseFieldOptions& options)
    : impl_(std::make_unique<Impl>()) {
  std::call_once(g_vdb_init, [] { openvdb::initialize(); });
  validate_segments(segments);
  if (!(options.voxel > 0) || !std::isfinite(options.voxel) || !(options.band > 0) || !std::isfinite(options.band) ||
      options.block < 8 || !(options.seed_radius >= 0.7071067811865476))
    throw ArgumentError("SparseDistanceField: need voxel > 0, band > 0, block >= 8 and seed_radius >= sqrt(2)/2 (got voxel " +
                        std::to_string(options.voxel) + ", band " + std::to_string(options.band) + ", block " +
                        std::to_string(options.block) + ")");
  check_threads(options.threads, "SparseDistanceField: SparseFieldOptions::threads");
  Impl& m = *impl_;
  m.segments = std::move(segments);
  m.opt = options;
  const float band = float(options.band);
  m.dist = openvdb::FloatGrid::create(band);
  m.labels = openvdb::Int32Grid::create(-1);
  for (const Segment& s : m.segments) { m.bounds.add(s.a); m.bounds.add(s.b); }
  if (m.segments.empty()) return;
  m.bounds = {m.bounds.x0 - options.band, m.bounds.y0 - options.band, m.bounds.x1 + options.band, m.bounds.y1 + options.band};
  const double h = options.voxel;
  const long B = options.block;
  const double bw = B * h;  // block width, world units
  const double lim = double(1 << 29) * h;
  if (m.bounds.x0 < -lim || m.bounds.x1 > lim || m.bounds.y0 < -lim || m.bounds.y1 > lim)
    throw ArgumentError("SparseDistanceField: segments beyond +-2^29 voxels; use a larger voxel size");

  // Blocks within band of each segment, with their candidate segments.
  std::map<std::pair<long, long>, std::vector<int>> blocks;
  for (std::size_t s = 0; s < m.segments.size(); ++s) {
    const Segment& g = m.segments[s];
    const long bx0 = long(std::floor((std::min(g.a.x, g.b.x) - options.band) / bw));
    const long bx1 = long(std::floor((std::max(g.a.x, g.b.x) + options.band) / bw));
    const long by0 = long(std::floor((std::min(g.a.y, g.b.y) - options.band) / bw));
    const long by1 = long(std::floor((std::max(g.a.y, g.b.y) + options.band) / bw));
    for (long by = by0; by <= by1; ++by)
      for (long bx = bx0; bx <= bx1; ++bx) {
        // Skip blocks of the box that are farther than band from the segment.
        const Box2 bb{bx * bw, by * bw, (bx + 1) * bw, (by + 1) * bw};
        const Vec2 c{0.5 * (bb.x0 + bb.x1), 0.5 * (bb.y0 + bb.y1)};
        if (segment_distance(g, c) > options.band + 0.7072 * bw) continue;
        blocks[{bx, by}].push_back(int(s));
      }
  }
  std::vector<std::pair<std::pair<long, long>, std::vector<int>>> work(blocks.begin(), blocks.end());
  std::vector<openvdb::FloatTree::Ptr> dtrees(work.size());
  std::vector<openvdb::Int32Tree::Ptr> ltrees(work.size());
  const long M = long(std::ceil(options.band / h)) + 2;  // margin, voxels
  auto run = [&](std::size_t k) {
    const auto& [key, cand] = work[k];
    const long i0 = key.first * B - M, j0 = key.second * B - M;
    Grid g;
    g.origin = {i0 * h, j0 * h};
    g.pixel = h;
    g.width = int(B + 2 * M);
    g.height = int(B + 2 * M);
    const Box2 region = g.box();
    std::vector<Segment> local;
    std::vector<int> back;
    for (int s : cand) {
      Segment c = m.segments[s];
      if (clip_to(region, c)) {
        c.a = {std::clamp(c.a.x, region.x0, region.x1), std::clamp(c.a.y, region.y0, region.y1)};
        c.b = {std::clamp(c.b.x, region.x0, region.x1), std::clamp(c.b.y, region.y0, region.y1)};
        local.push_back(c);
        back.push_back(s);
      }
    }
    auto dt = openvdb::FloatTree::Ptr(new openvdb::FloatTree(band));
    auto lt = openvdb::Int32Tree::Ptr(new openvdb::Int32Tree(-1));
    if (!local.empty()) {
      EdtOptions eo;
      eo.seed_radius = options.seed_radius;
      eo.threads = 1;  // the blocks run in parallel
      const DistanceField f = distance_transform(g, std::move(local), eo);
      openvdb::tree::ValueAccessor<openvdb::FloatTree> da(*dt);
      openvdb::tree::ValueAccessor<openvdb::Int32Tree> la(*lt);
      for (long j = M; j < M + B; ++j)
        for (long i = M; i < M + B; ++i) {
          const int l = f.label_at(int(i), int(j));
          if (l < 0) continue;
          const int s = back[l];
          const double d = segment_distance(m.segments[s], g.centre(int(i), int(j)));
          if (!(d < options.band)) continue;
          const openvdb::Coord c(int(i0 + i), int(j0 + j), 0);
          da.setValue(c, float(d));
          la.setValue(c, s);
        }
    }
    dtrees[k] = dt;
    ltrees[k] = lt;
  };
  for_range(options.threads, work.size(), std::size_t{1}, [&](std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k) run(k);
  });
  for (std::size_t k = 0; k < work.size(); ++k) {
    m.dist->tree().merge(*dtrees[k], openvdb::MERGE_ACTIVE_STATES);
    m.labels->tree().merge(*ltrees[k], openvdb::MERGE_ACTIVE_STATES);
  }
  m.dist->setTransform(openvdb::math::Transform::createLinearTransform(h));
  m.labels->setTransform(openvdb::math::Transform::createLinearTransform(h));
  m.dist->setName("distance");
  m.labels->setName("label");
}

SparseDistanceField::~SparseDistanceField() = default;
SparseDistanceField::SparseDistanceField(SparseDistanceField&&) noexcept = default;
SparseDistanceField& SparseDistanceField::operator=(SparseDistanceField&&) noexcept = default;

const std::vector<Segment>& SparseDistanceField::segments() const { return impl_->segments; }
Box2 SparseDistanceField::bounds() const { return impl_->bounds; }
double SparseDistanceField::far_distance() const { return impl_->opt.band; }
const SparseFieldOptions& SparseDistanceField::options() const { return impl_->opt; }

int SparseDistanceField::label(Vec2 p) const {
  const Impl& m = *impl_;
  if (m.segments.empty() || !std::isfinite(p.x) || !std::isfinite(p.y)) return -1;
  const Box2& b = m.bounds;
  if (!(p.x >= b.x0 && p.x <= b.x1 && p.y >= b.y0 && p.y <= b.y1)) return -1;
  const double u = p.x / m.opt.voxel - 0.5, v = p.y / m.opt.voxel - 0.5;
  const int i0 = int(std::floor(u)), j0 = int(std::floor(v));
  const openvdb::Int32Tree& t = m.labels->tree();
  int best = -1;
  double bd = 0;
  for (int dj = 0; dj < 2; ++dj)
    for (int di = 0; di < 2; ++di) {
      int l = -1;
      if (!t.probeValue(openvdb::Coord(i0 + di, j0 + dj, 0), l) || l < 0) continue;
      const double d = segment_distance(m.segments[l], p);
      if (best < 0 || d < bd || (d == bd && l < best)) { best = l; bd = d; }
    }
  if (best >= 0 && !(bd < m.opt.band)) return -1;
  return best;
}

float SparseDistanceField::voxel_distance(int i, int j) const {
  return impl_->dist->tree().getValue(openvdb::Coord(i, j, 0));
}
int SparseDistanceField::voxel_label(int i, int j) const {
  return impl_->labels->tree().getValue(openvdb::Coord(i, j, 0));
}
std::size_t SparseDistanceField::active_voxels() const { return std::size_t(impl_->labels->activeVoxelCount()); }
std::size_t SparseDistanceField::memory_bytes() const {
  return std::size_t(impl_->dist->memUsage() + impl_->labels->memUsage());
}

}  // namespace surf2d::distance
