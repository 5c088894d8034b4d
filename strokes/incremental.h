#pragma once
// The stroke-driven pipeline (strokes.h) kept alive between runs, for the
// viewer's Cornsweet mode (`surf2d view photo.jpg --cornsweet`): what depends
// on the photo alone is computed once, what depends on one stroke is kept per
// stroke, and each later stage is redone only when what it reads changed.
//
//   once per photo (and channel, texture options):
//     linearize, the edge field (strokes/edge_strokes.h), the raw
//     textureness and its scale, the headroom, the plane the signs are
//     decided on;
//   per edge stroke (kept while the stroke exists, whatever its number):
//     thinning, snapping, trimming (snap_edge_stroke);
//   when the edge strokes changed: the junction split and the network, the
//     fitting, the edge mask, the side map;
//   when the texture strokes changed: T;
//   when curves, barriers, sigma, w or the sign band changed: signs, the
//     drawing, Solution 1;
//   when anything changed: heights (lambda), the surfaces, D, the finish, the
//     output — of the pixels the change can reach only (below).
//
// Local per-pixel stages. The new surfaces are tessellated and their faces
// compared with the kept tessellation's (positions, D, how each sits in its
// grid: cornsweet::SurfaceMesh::face_outline); the faces kept in the same
// order are matched (a longest increasing run), the others are "changed".
// Only the window below is needed of them, so the comparison stops once that
// is the whole photo: the faces of surfaces without a pair and the faces
// whose key the other mesh lacks (changed whatever the matching) are taken
// first (sigma inf's new edge: the cut ring's outer surface, 1 MP).
// D is re-rendered on the window the changed faces (old and new) can reach —
// their bounding box grown by a pixel, widened to the rasteriser's tiles and
// to the photo's right edge (coverage is a prefix sum along each row) — with
// the rasteriser's sub-window (same bits as the whole image); the surface
// numbers kept faces have are renumbered elsewhere. The finish (wrong side,
// fill, anti-aliasing, guard, barrier walls) and the output are redone on
// that window, plus where the side map, the edge image or the barriers
// changed, grown by the finish's reach (cornsweet::finish_reach). Whenever
// that cannot be exact (the majority orientation of the faces changed, a
// surface's faces went to two surfaces, a kept surface's (curve, side) pairs
// or which sides have surfaces changed, the finish or the halo colours
// changed, the first run) the stage runs on the whole photo.
//
// run() gives the result strokes::enhance() gives for the same photo, strokes
// and options, bit for bit (enhance() is a Pipeline run once; tests/strokes
// and tests/viewer compare the two after sequences of edits).
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <vector>

#include "strokes/strokes.h"

namespace surf2d::strokes {

/// What the last run() did (for the viewer's panel, its stats action and the
/// bench): the stages redone and their wall milliseconds.
struct PipelineUpdate {
  bool changed = false;         ///< false: nothing to redo, the kept result was returned
  int strokes_snapped = 0;      ///< edge strokes thinned and snapped in this run
  int strokes_kept = 0;         ///< edge strokes whose snapping was reused
  bool chains = false, texture = false, meshes = false;  ///< stages redone
  /// The per-pixel stages: local (only the pixels the change can reach; see
  /// Pipeline) or of the whole photo, and how many pixels D was rendered on
  /// and finished / output on.
  bool local = false;
  long long render_pixels = 0, finish_pixels = 0;
  /// The local update's comparison of the faces: how many faces of kept
  /// (paired) surfaces were matched by content, and whether it stopped
  /// before the end because D's window was already the whole photo.
  long long faces_matched = 0;
  bool faces_whole_early = false;
  double snap_ms = 0, chains_ms = 0, texture_ms = 0, meshes_ms = 0, sides_ms = 0, surfaces_ms = 0, render_ms = 0,
         finish_ms = 0, output_ms = 0, total_ms = 0;
  /// The side map runs alongside Solution 1, the surfaces and D (on the
  /// pipeline's threads, when it has more than one): sides_ms is its own wall
  /// time, sides_wait_ms how long the finish then waited for it.
  bool sides_alongside = false;
  double sides_wait_ms = 0;
};

class Pipeline {
 public:
  /// The photo-wide stages for an upright photo. `field_box`: where the edge
  /// field is computed (empty: the whole photo; strokes outside a given box
  /// must not be run). Throws as enhance() does (grey photo and chroma).
  Pipeline(const photo::Photo& input, const Options& options, const Box2& field_box = {});
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  const Options& options() const { return options_; }
  /// New options. A change of the channel or the texture options redoes the
  /// photo-wide stages; of the edge-stroke options every stroke's snapping;
  /// of the fit options the fitting; the rest only what reads them.
  void set_options(const Options& options);

  /// The result for `set` (of the photo's size: InputError otherwise, as
  /// enhance()). The reference stays valid until the next run() or
  /// set_options(). When a stage throws, the next run() redoes every stage
  /// after the snapping.
  const Result& run(const StrokeSet& set);
  /// The kept result moved out (the pipeline must not be run again).
  Result take() { return std::move(result_); }
  const PipelineUpdate& last_update() const { return update_; }
  const photo::Photo& input() const { return input_; }

 private:
  struct Snap;
  void photo_stages();
  const SnappedStroke& snapped(const Stroke& s, bool* fresh);
  const Result& run_stages(const StrokeSet& set);

  photo::Photo original_, input_;
  Options options_;
  Box2 field_box_;
  Result result_;
  EdgeField field_;
  cornsweet::Plane raw_texture_;
  cornsweet::TextureScale texture_scale_;
  cornsweet::Headroom room_;
  cornsweet::Plane sign_plane_;
  std::list<Snap> snaps_;
  // what the kept stages were computed from
  struct Keys;
  std::unique_ptr<Keys> keys_;
  PipelineUpdate update_;
};

namespace detail {
/// The stages shared by Pipeline and enhance_detected() (strokes.cpp).
struct Stages {
  cornsweet::SurfaceOptions so;  ///< options.cornsweet.surface as the channel needs it
  cornsweet::ApplyOptions ao;
};
Stages stage_options(const Options& o);
/// Signs, the drawing with the barrier segments of res.barrier, Solution 1.
void mesh_stage(Result& res, const cornsweet::Plane& sign_plane, const Stages& st, int width, int height);
/// What the local per-pixel stages keep between runs (Pipeline).
struct LocalState;
/// Heights, surfaces, D, the finish, the barrier walls, the channel's output
/// (`set`: the halo colours of --channel rgb; null: white). With `local`
/// (valid: from the last run on the same photo and options) only the pixels
/// the change can reach are redone, `changed` being where the side map, the
/// edge image or the barriers changed since; the result is the same bits.
/// `sides_ready` (optional) is called once, after D is rendered and before
/// `sides` or `changed` is read: the caller may compute them alongside the
/// surfaces and D until then (Pipeline does).
void surface_stage(Result& res, const photo::Photo& input, const cornsweet::Headroom& room,
                   const cornsweet::SideMap& sides, const Stages& st, const StrokeSet* set, const Options& o,
                   PipelineUpdate* update = nullptr, LocalState* local = nullptr,
                   const cornsweet::PixelRect& changed = {}, const std::function<void()>& sides_ready = {});
/// D, coverage and owner of no surface.
void empty_depth(cornsweet::Result& r, int width, int height);
}  // namespace detail

}  // namespace surf2d::strokes
