#pragma once
// Dense labelled Euclidean distance transform of a set of segments over a
// raster grid (dissertation §4.2.1 "discrete distance transform", with the
// nearest-feature index MATLAB's bwdist gives, Appendix A.1).
//
// Algorithm (O(W*H + seeding), TBB-parallel over bands of about 32k pixels
// (32 rows at 1024 wide), each band processed while it is in cache):
//  1. Seeding: every pixel centre within `seed_radius` pixels of a segment is
//     a seed, labelled with its exact nearest segment (min over the segments
//     within seed_radius; each segment visits only the pixels of its capsule,
//     row by row, 16 at a time with AVX-512). Per band the seeds are kept as
//     a short list.
//  2. A labelled separable exact EDT of the seed set: per column the nearest
//     seed (row by row, from the nearest seed above and below each column,
//     updated only at the row's seeds, vectorised across columns; bands
//     chained by per-band carries), then per row the nearest column,
//     carrying the seed's label. The row pass is a windowed scan:
//     each pixel takes the minimum of the exact integer key
//     ((q - x)^2 + dy[q]^2, then q - x) over the columns q = x, x +- 1, ...,
//     stopping once the offset alone exceeds the best squared distance (16
//     pixels of 4 rows at a time with AVX-512, 8 pixels with AVX2; the
//     nearest column never moves left along a row, which bounds the scan to
//     the left). Pixels
//     with no seed within 112 columns, and every row on CPUs without AVX2,
//     take the lower envelope of parabolas (Felzenszwalb & Huttenlocher
//     2012) instead, in exact integer arithmetic. Both give the exact nearest
//     seed with ties to the left-most column, so every path agrees bit for
//     bit (SURF2D_EDT_ISA=scalar|avx2|avx512 narrows the path, for tests).
//  3. Each pixel stores the exact Euclidean distance (float) from its centre
//     to the segment of its label (a dense vectorised pass per row; AVX-512
//     permutes or gathers, AVX2 gathers, the same IEEE operations otherwise).
// The output arrays are written once; with `parallel` they are allocated by
// other threads while the seeding runs. distance_transform_into reuses them.
//
// What "exact" means here: the stored distance d is the exact distance to a
// real segment (the label's), so d >= D, the brute-force min over all
// segments at that pixel centre. Pixels within seed_radius of a segment are
// exact (d == D, label == brute-force argmin up to ties). Elsewhere the label
// is the segment owning the nearest seed; that seed is at most
// D - seed_radius + sqrt(2)/2 px from the pixel and at most seed_radius from
// its segment, so 0 <= d - D <= sqrt(2) pixels (kLabelErrorBound). The label
// therefore equals the brute-force argmin wherever the second-nearest segment
// is more than sqrt(2) px further away than the nearest. In practice errors
// only appear within about a pixel of the medial axis.
#include <cstdint>
#include <vector>

#include "core/types.h"
#include "distance/query.h"
#include "distance/segment.h"

namespace surf2d::distance {

/// A raster: pixel (i, j) covers [origin.x + i*pixel, +pixel) x [origin.y + j*pixel, +pixel);
/// its centre is origin + ((i + 0.5) * pixel, (j + 0.5) * pixel). Row j is contiguous.
struct Grid {
  Vec2 origin;
  double pixel = 1;
  int width = 0, height = 0;
  /// Centre of pixel (i, j).
  Vec2 centre(int i, int j) const { return {origin.x + (i + 0.5) * pixel, origin.y + (j + 0.5) * pixel}; }
  Box2 box() const { return {origin.x, origin.y, origin.x + width * pixel, origin.y + height * pixel}; }
};
/// Grid of pixel size `pixel` covering box (rounded outwards). Throws ArgumentError for an empty box or pixel <= 0.
Grid grid_covering(const Box2& box, double pixel);

/// Upper bound, in pixels, of stored distance minus true distance (see above).
inline constexpr double kLabelErrorBound = 1.4142135623730951;

struct EdtOptions {
  double seed_radius = 1.5;  ///< pixels; must be >= sqrt(2)/2 for the bound to hold
  bool parallel = true;      ///< false: run every pass serially (same result bit for bit)
};

/// Labelled distance raster; implements DistanceQuery (label(p): of the 4
/// pixel centres around p, the label whose segment is nearest to p).
class DistanceField : public DistanceQuery {
 public:
  DistanceField() = default;
  DistanceField(Grid grid, std::vector<Segment> segments, std::vector<float> distance, std::vector<std::int32_t> labels);

  const Grid& grid() const { return grid_; }
  int width() const { return grid_.width; }
  int height() const { return grid_.height; }
  /// Exact distance (world units) from the centre of pixel (i, j) to its label's segment; +inf if no segments.
  float distance_at(int i, int j) const { return distance_[std::size_t(j) * grid_.width + i]; }
  /// Nearest segment of pixel (i, j) (see the bound above); -1 if no segments.
  std::int32_t label_at(int i, int j) const { return labels_[std::size_t(j) * grid_.width + i]; }
  const std::vector<float>& distances() const { return distance_; }
  const std::vector<std::int32_t>& labels() const { return labels_; }
  /// Bilinear interpolation of the stored distances (clamped at the border).
  double interpolated_distance(Vec2 p) const;

  const std::vector<Segment>& segments() const override { return segments_; }
  int label(Vec2 p) const override;
  Box2 bounds() const override { return grid_.box(); }
  double far_distance() const override;

 private:
  friend void distance_transform_into(DistanceField&, const Grid&, std::vector<Segment>, const EdtOptions&);
  Grid grid_;
  std::vector<Segment> segments_;
  std::vector<float> distance_;
  std::vector<std::int32_t> labels_;
};

/// The labelled EDT described above. O(W*H + sum over segments of their
/// seeded pixels); parallel result == serial result. Each thread that ran it
/// keeps its band scratch (about 24 bytes x max(32k, W) pixels, at most
/// 24 MB) for the next call. Throws InputError for
/// non-finite segments, ArgumentError for an empty grid or bad options.
DistanceField distance_transform(const Grid& grid, std::vector<Segment> segments, const EdtOptions& options = {});

/// distance_transform into `field`, reusing its arrays when they already have
/// grid's size (no allocation, no page faults: the steady state of repeated
/// transforms, e.g. interactive editing). Same result bit for bit. Bad input
/// throws as distance_transform does, before `field` is touched; should the
/// transform itself fail (std::bad_alloc), `field` is left empty.
void distance_transform_into(DistanceField& field, const Grid& grid, std::vector<Segment> segments,
                             const EdtOptions& options = {});

/// Reference: brute-force min over all segments at every pixel centre (O(W*H*n)), for tests.
DistanceField distance_transform_brute_force(const Grid& grid, std::vector<Segment> segments);

}  // namespace surf2d::distance
