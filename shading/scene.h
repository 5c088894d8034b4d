#pragma once
// A shading drawing turned into a picture and kept up to date (§5.3):
// per layer, the control meshes (offset/, Solution 2 by default, §4.2.6),
// one Catmull-Clark surface per mesh (shading/surface.h), the flat image I
// (shading/regions.h), the surfaces rasterised one by one over their pixel
// windows and summed by coverage into S, and the composition of every
// layer (shading/compose.h).
//
// Incremental: an attribute edit that keeps the extent (height, shape,
// colour) re-evaluates only the surfaces of that curve — no meshing — and
// recomposes only their pixel windows; every other pixel keeps its bits. A
// changed extent, a moved control point or a new curve meshes the layer
// again. The picture after any sequence of edits is bit-identical to a fresh
// render of the edited drawing (the sums run in the same order).
//
// Clipping avoidance (§5.3.1): per column, the base height h is reduced so
// that I_L + z stays in [0, 100] (luminance) or z in [0, 1] (rgb), with I_L
// the flat image's luminance sampled along the column and its neighbours
// (the surface lies in the convex hull of its control points, and every z is
// alpha_j h with alpha_j in [0, 1]); the whole profile of the column scales,
// nothing is clipped.
#include <memory>
#include <string>
#include <vector>

#include "gradmesh/image.h"
#include "gradmesh/view.h"
#include "core/errors.h"
#include "offset/offset.h"
#include "shading/drawing.h"
#include "shading/raster.h"
#include "shading/regions.h"
#include "shading/surface.h"

namespace surf2d::shading {

struct SceneOptions {
  /// Catmull-Clark steps (the chapter's 2). With `adaptive_levels`, the
  /// fewest: a surface (and the outlines along its curves) takes more steps,
  /// up to `max_levels`, where its edge's chords would stand more than
  /// `chord_pixels` off the curve at the output resolution.
  int levels = 2;
  bool adaptive_levels = true;
  int max_levels = 5;
  double chord_pixels = 0.2;
  int solution = 2;          ///< control meshes: Solution 2 (default) or 1
  bool raster_meshing = false;  ///< offset's --raster (discrete distance transform)
  bool fix_folds = true;     ///< Solution 2: shrink extents where meshes fold (§4.2.4)
  int threads = 0;           ///< 0: all cores, 1: serial, K: K threads (core/parallel.h); same bits for all
  bool medial_axis = false;  ///< keep the medial axis in offset_result().debug (for offset::write_debug_svg)
};

/// What the last render() did and how long it took (milliseconds).
struct FrameStats {
  double mesh_ms = 0, surface_ms = 0, raster_ms = 0, flat_ms = 0, composite_ms = 0, total_ms = 0;
  /// The same stages in process CPU time (all threads summed), which other
  /// load on the machine does not inflate.
  double mesh_cpu_ms = 0, surface_cpu_ms = 0, raster_cpu_ms = 0, flat_cpu_ms = 0, composite_cpu_ms = 0,
         total_cpu_ms = 0;
  int layers_meshed = 0;
  /// Layers whose outlines and flat image were made while they were meshed
  /// (threads > 1) and kept (no mesh tied a curve to another level).
  int flats_overlapped = 0;
  int surfaces_updated = 0, surfaces_total = 0;
  int heights_reduced = 0;  ///< columns whose height clipping avoidance reduced (all layers, latest evaluation)
  Window recomposed;        ///< the pixels composed again
};

class Scene {
 public:
  /// Validates the drawing (shading::validate: InputError naming the element).
  explicit Scene(ShadingDrawing drawing, const SceneOptions& options = {});
  ~Scene();

  const ShadingDrawing& drawing() const { return drawing_; }
  const SceneOptions& options() const { return options_; }
  /// Warnings of the latest meshing of every layer ("layers[k]: ...").
  Warnings warnings() const;

  /// The output window (mesh coordinates) and size; invalidates the pixels.
  void set_view(const View& view, int width, int height);
  const View& view() const { return view_; }
  int width() const { return width_; }
  int height() const { return height_; }

  /// Brings everything up to date and returns the picture (RGBA floats,
  /// sRGB-encoded, straight alpha), computed with options().threads. Throws
  /// ArgumentError without a view or for threads < 0.
  const Image& render();
  const FrameStats& stats() const { return stats_; }
  /// The layers' flat images composed without shading (after render()).
  Image flat_picture() const;

  // Products of the latest render(), per layer.
  int num_layers() const { return static_cast<int>(layers_.size()); }
  const std::vector<offset::ControlMesh>& meshes(int layer) const;
  const offset::OffsetResult& offset_result(int layer) const;
  const std::vector<Surface>& surfaces(int layer) const;
  const FlatImage& flat(int layer) const;
  /// S of the luminance surfaces (sum of coverage * S), width * height.
  const std::vector<float>& depth(int layer) const;
  /// S of the rgb surfaces (sum of coverage * S), width * height.
  const std::vector<float>& rgb_depth(int layer) const;
  /// Region outlines as drawn (the curves' limit polylines).
  const std::vector<RegionOutline>& outlines(int layer) const;
  /// The subdivision level each curve's outline uses.
  const std::vector<int>& curve_levels(int layer) const;

  // Edits. Indices are checked (ArgumentError); values are checked as the
  // reader checks them (InputError naming the element).
  /// One side of one control point. Keeps the meshes unless the extent changed.
  void set_attributes(int layer, int curve, int side, int point, const offset::SideAttributes& a);
  /// Replaces a curve (geometry, kind, composition, ...): meshes the layer again.
  void set_curve(int layer, int curve, const offset::DrawingCurve& c);
  /// Replaces a region's fill and opacity (its loops stay): the flat image only.
  void set_region_fill(int layer, int region, const Color3& fill, double opacity);
  /// A layer's blend mode and opacity: the composition only (no meshing, no
  /// surface evaluated again).
  void set_layer_style(int layer, Blend blend, double opacity);
  /// Replaces a whole layer (curves added or deleted, regions, background):
  /// validated as the reader validates (InputError naming the element; the
  /// scene is unchanged then), then the layer is meshed again.
  void set_layer(int layer, const Layer& replacement);
  /// Marks everything stale (the next render() is a full one).
  void invalidate();

 private:
  struct LayerState;
  void render_frame();  ///< render()'s work, in the threads' arena
  void mesh_layer(int l);
  void update_outlines(int l);
  /// Every curve's outline level before surfaces tie curves together.
  std::vector<int> curve_levels_alone(int l) const;
  /// The outlines, region index and flat image of layer l at
  /// curve_levels_alone(l), while the layer is meshed (render_frame()).
  void speculate_flat(int l);
  void update_surface(int l, int s);
  void accumulate(int l, const Window& w);
  void compose(const Window& w);
  std::pair<double, double> height_bounds(int l, const offset::Column& c, bool rgb) const;

  ShadingDrawing drawing_;
  SceneOptions options_;
  View view_;
  int width_ = 0, height_ = 0;
  std::vector<std::unique_ptr<LayerState>> layers_;
  Image image_;
  FrameStats stats_;
};

}  // namespace surf2d::shading
