#pragma once
// Sparse narrow-band distance field for canvases too large to rasterise
// densely (e.g. 100k x 100k units with extents of a few hundred). Storage is
// OpenVDB (a FloatGrid of distances and an Int32Grid of nearest-segment labels,
// only voxels within `band` of a segment are active); OpenVDB stays inside
// sparse_field.cpp. The values are computed block by block with the same
// labelled EDT as DistanceField (each block of `block` voxels is transformed
// together with a margin of `band` so every segment that can be nearest
// within the band is seen), so values and the error bound are those of
// distance_field.h. Queries beyond the band return label -1 and distance = band.
#include <cstddef>
#include <memory>
#include <vector>

#include "distance/query.h"
#include "distance/segment.h"

namespace surf2d::distance {

struct SparseFieldOptions {
  double voxel = 1;        ///< voxel size (world units)
  double band = 300;       ///< narrow-band half width (world units); far value
  int block = 256;         ///< voxels per block side for the blockwise EDT
  double seed_radius = 1.5;  ///< voxels, as EdtOptions
  int threads = 0;         ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same result
};

class SparseDistanceField : public DistanceQuery {
 public:
  /// Builds the field. Cost O(number of blocks within band * (block + 2 band/voxel)^2).
  /// Throws InputError for non-finite segments, ArgumentError for bad options.
  SparseDistanceField(std::vector<Segment> segments, const SparseFieldOptions& options = {});
  ~SparseDistanceField() override;
  SparseDistanceField(SparseDistanceField&&) noexcept;
  SparseDistanceField& operator=(SparseDistanceField&&) noexcept;

  const std::vector<Segment>& segments() const override;
  /// Of the active voxels among the 4 voxel centres around p, the label whose
  /// segment is nearest to p; -1 if none is active. Thread-safe.
  int label(Vec2 p) const override;
  Box2 bounds() const override;
  double far_distance() const override;

  /// Stored distance of voxel (i, j) (centre at ((i + 0.5) voxel, (j + 0.5) voxel)), band if inactive.
  float voxel_distance(int i, int j) const;
  /// Stored label of voxel (i, j), -1 if inactive.
  int voxel_label(int i, int j) const;
  std::size_t active_voxels() const;
  /// Memory of the two OpenVDB grids, bytes.
  std::size_t memory_bytes() const;
  const SparseFieldOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace surf2d::distance
