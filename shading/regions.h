#pragma once
// The flat image I of a layer (§5.3.2): its background and its regions, each
// a flat colour inside its loops (even-odd with its holes), painted in order
// over each other with their opacity ("over", on sRGB-encoded values as SVG
// paints). Region outlines are the curves as the surfaces draw them
// (shading/curve_geometry.h), so flat colours and surfaces meet exactly.
// Coverage comes from Cairo (anti-aliased fills of the outlines in pixel
// coordinates); colours stay in float.
#include <optional>
#include <vector>

#include "gradmesh/view.h"
#include "core/types.h"
#include "shading/drawing.h"

namespace surf2d::shading {

/// The closed outline of a loop: each piece's limit polyline (its level from
/// `curve_levels[curve]`, reversed where the piece is), shared end points
/// once. Not repeated at the end.
std::vector<Vec2> loop_polyline(const offset::Drawing& curves, const Loop& loop, const std::vector<int>& curve_levels);
/// The same with one level for every curve.
std::vector<Vec2> loop_polyline(const offset::Drawing& curves, const Loop& loop, int levels);

/// A region's outlines: boundary first, then holes.
struct RegionOutline {
  std::vector<std::vector<Vec2>> loops;
  Box2 box;
  Color3 fill{1, 1, 1};
  double opacity = 1;
  /// Even-odd point-in-region test (boundary first, holes): core/geometry.h's
  /// point_in_polygon() per loop, over the edges of p's slab when indexed.
  bool contains(Vec2 p) const;
  /// Bins every loop's edges into horizontal slabs (region_outlines() does),
  /// so contains() tests only the edges whose height range can hold p.y —
  /// the only ones whose crossing test can flip: the same answers. Call it
  /// again after changing `loops`.
  void index_edges();

  /// Per loop: edge i (from vertex i to vertex i - 1, as point_in_polygon()
  /// pairs them) in every slab its y range meets (CSR, ascending).
  struct EdgeSlabs {
    double y0 = 0, inv_height = 0;
    std::vector<int> start, edges;
  };
  std::vector<EdgeSlabs> slabs;  ///< empty, or one per loop
};

/// The outlines of every region of the layer.
std::vector<RegionOutline> region_outlines(const Layer& layer, const std::vector<int>& curve_levels);

/// A straight-alpha float image: sRGB-encoded colour and coverage.
struct FlatImage {
  int width = 0, height = 0;
  std::vector<float> rgb;    ///< width * height * 3 (0 where alpha is 0)
  std::vector<float> alpha;  ///< width * height
};

/// Paints background and regions into the view (pixel (c, r) as in
/// gradmesh/view.h). Regions outside the view are skipped; each region is
/// rasterised only over its bounding box, with `threads` (core/parallel.h;
/// the same pixels for any).
FlatImage render_flat(const std::optional<Color3>& background, const std::vector<RegionOutline>& regions,
                      const View& view, int width, int height, int threads = 0);
/// The same into *out, reusing its buffers (a frame after frame of one size
/// allocates nothing).
void render_flat(const std::optional<Color3>& background, const std::vector<RegionOutline>& regions, const View& view,
                 int width, int height, int threads, FlatImage* out);

/// The flat colour at a point (the same painting, evaluated exactly): the
/// background and every region containing p composited in order. nullopt
/// where nothing is painted.
std::optional<Color3> flat_color_at(const std::optional<Color3>& background, const std::vector<RegionOutline>& regions,
                                    Vec2 p);

/// Regions binned on a uniform grid of their bounding boxes, for point
/// queries (flat_color_at over hundreds of regions).
class RegionIndex {
 public:
  RegionIndex() = default;
  explicit RegionIndex(const std::vector<RegionOutline>& regions);
  /// flat_color_at(background, regions, p), from the topmost opaque region
  /// containing p down.
  std::optional<Color3> color_at(const std::optional<Color3>& background, const std::vector<RegionOutline>& regions,
                                 Vec2 p) const;

 private:
  Box2 box_;
  int nx_ = 0, ny_ = 0;
  double cell_ = 1;
  std::vector<std::vector<int>> cells_;  ///< region indices, ascending (paint order)
};

}  // namespace surf2d::shading
