#pragma once
// The viewer's shading mode without OpenGL (viewer/shading_viewer.cpp draws
// it): a shading drawing (docs/drawing.md, JSON or SVG) kept as a
// shading::Scene, the selection (a curve, or one control point of it, one
// side or both), attribute edits and control-point moves with undo/redo,
// picking, the overlay (curves, control points, control meshes, the P_{i,3}
// fall-off curves) and atomic saves.
//
// Edits follow §5.3: an attribute change that keeps the extents (height,
// shape alpha/beta, colour) re-evaluates only the selected curve's surfaces
// and recomposes their pixel windows; a changed extent or a moved control
// point meshes the curve's layer again. Undo and redo apply the same kind of
// update, so undoing a height change is local too. The picture after any
// sequence of edits is bit-identical to `surf2d shade` of the saved drawing
// at the same view and size (shading/scene.h).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "gradmesh/image.h"
#include "gradmesh/view.h"
#include "photo/photo.h"
#include "shading/scene.h"
#include "strokes/shade_photo.h"
#include "viewer/gl_renderer.h"

namespace surf2d::viewer {

/// What is selected. curve < 0: nothing; point < 0: the whole curve;
/// side < 0: both sides.
struct ShadingSelection {
  int layer = -1, curve = -1, point = -1, side = -1;
  bool any() const { return curve >= 0; }
  friend bool operator==(const ShadingSelection&, const ShadingSelection&) = default;
};

/// The attribute keys of a curve side (docs/drawing.md); unset: unchanged.
struct AttributeChange {
  std::optional<double> extent, height, alpha2, beta2, alpha3, beta3, weight;
  std::optional<Color3> color;
  bool empty() const {
    return !extent && !height && !alpha2 && !beta2 && !alpha3 && !beta3 && !weight && !color;
  }
};

struct ShadingOverlayFlags {
  bool curves = true;     ///< the curves as the surfaces draw them (limit polylines)
  bool points = true;     ///< control points (and the control polygon of the selected curve)
  bool meshes = false;    ///< the control meshes' edges
  bool falloff = false;   ///< the P_{i,3} fall-off curves (row 3 of every mesh)
};

/// What the last update did, for the panel and scripts.
struct ShadingUpdate {
  bool remeshed = false;     ///< a layer was meshed again
  int surfaces_updated = 0;  ///< surfaces evaluated again
  int surfaces_total = 0;
  shading::Window recomposed;  ///< pixels composed again
  double ms = 0;             ///< wall time of the render
};

/// True for a *.svg path (any case).
bool has_svg_extension(const std::filesystem::path& path);
/// A shading drawing from *.svg (shading/svg_import.h; its warnings added to
/// `warnings`) or JSON.
shading::ShadingDrawing read_any_drawing(const std::filesystem::path& path, Warnings& warnings);

class ShadingSession {
 public:
  /// Reads a shading drawing: *.svg (shading/svg_import.h) or JSON. Throws
  /// IoError / ParseError / InputError naming the file; the session is
  /// unchanged then.
  void open(const std::filesystem::path& path, const shading::SceneOptions& options = {});
  /// Over a photograph (chapter 8, §8.1.2; `surf2d view DRAWING --over
  /// PHOTO`): the scene is rendered at the photo's pixels (view [0, W] x
  /// [0, H]; set_view() leaves it alone) on the drawing with its ground made
  /// neutral (strokes::prepare_over()), and render() also makes over_result():
  /// the photo with the luminance shading applied, side correction included
  /// — the bits `surf2d shade SAVED.json --over PHOTO` writes. save() writes
  /// the backgrounds and region fills as they were read; region fills cannot
  /// be edited (they are not painted over a photo). Throws as open() and
  /// photo::read_photo() do; the session is unchanged then.
  void open_over(const std::filesystem::path& drawing, const std::filesystem::path& photo,
                 const shading::SceneOptions& options = {});
  bool over() const { return over_ != nullptr; }
  /// After render() (over() only; ArgumentError otherwise).
  const strokes::ShadeOverResult& over_result() const;
  /// Writes over_result()'s image (PNG, JPEG or TIFF by the extension, atomically).
  void save_result(const std::string& path) const;
  bool loaded() const { return scene_ != nullptr; }
  const std::string& path() const { return path_; }
  /// Where save() writes by default: the drawing itself for JSON; for an
  /// SVG, the same name with ".json" instead of ".svg" (the SVG is never
  /// overwritten: the drawing format is what holds every attribute).
  std::string default_save_path() const;
  bool dirty() const { return dirty_; }
  const Warnings& warnings() const { return warnings_; }

  shading::Scene& scene() { return *scene_; }
  const shading::Scene& scene() const { return *scene_; }
  const shading::ShadingDrawing& drawing() const { return scene_->drawing(); }
  /// The default view (the domain or page).
  View default_view() const;

  /// The view and the picture's size (a change re-renders everything).
  void set_view(const View& view, int width, int height);
  /// Brings the picture up to date. After an edit that made the drawing
  /// unrenderable (meshing failed), the edit is undone, the error rethrown.
  const Image& render();
  const ShadingUpdate& last_update() const { return update_; }

  // Selection and picking (drawing coordinates).
  const ShadingSelection& selection() const { return selection_; }
  /// Throws ArgumentError naming what is out of range.
  void select(const ShadingSelection& s);
  /// The control point within `radius` of `p` nearest to it (its curve's
  /// point, both sides), else the curve whose drawn line passes within
  /// `radius` (whole curve), else nothing. Upper layers first.
  ShadingSelection pick(Vec2 p, double radius) const;
  /// The attributes of the selection (its first point and side).
  offset::SideAttributes selected_attributes() const;
  /// "layers[0].curves[2] 'rim' point 3, left side"
  std::string describe(const ShadingSelection& s) const;

  // Edits (undoable). Values are checked as the reader checks them
  // (InputError naming the element); nothing changes on error.
  /// Applies `change` to the selection: its point (or every point) and its
  /// side (or both). Local unless the extent changes. With `merge`, the
  /// change joins the previous undo step when that step changed the same
  /// curve and nothing was undone since (a slider being dragged is one step).
  void change_attributes(const AttributeChange& change, bool merge = false);
  /// Moves control point `point` of the selected curve to `to` (meshes the
  /// layer again). With `preview`, only the drawing's curve is shown moved
  /// (overlay), and the move is one undo step when end_move() commits it.
  void move_point(int point, Vec2 to);
  void preview_move(int point, Vec2 to);
  void end_move();
  bool moving() const { return preview_.has_value(); }
  /// Inserts a control point after point `after` of the selected curve, at
  /// the middle of the control-polygon edge to the next point (a closed
  /// curve wraps; an open curve's last point has no next: ArgumentError),
  /// with `after`'s attributes and no corner tag; selects it. Meshes again.
  void insert_point(int after);
  /// Deletes control point `point` of the selected curve (an open curve keeps
  /// at least 2 points, a closed one 3: ArgumentError). Meshes again.
  void delete_point(int point);
  /// A new shading curve in `layer` through `points` (>= 2 open, >= 3
  /// closed), with the drawing's §5.4 defaults (extent default_extent, height
  /// 20); selects it. Checked as the reader checks (InputError); meshes the
  /// layer again.
  void add_curve(int layer, const std::vector<Vec2>& points, bool closed);
  /// Deletes the selected curve. A curve that bounds a region cannot go
  /// (InputError naming the region: the region would lose its outline).
  void delete_curve();
  /// A region's fill (sRGB) and opacity [0, 1]: the flat image and the
  /// composition only. `merge` as for change_attributes (a colour picker
  /// being dragged is one step).
  void set_region_fill(int layer, int region, const Color3& fill, double opacity, bool merge = false);
  /// A layer's blend mode and opacity: the composition only.
  void set_layer_style(int layer, shading::Blend blend, double opacity, bool merge = false);

  bool can_undo() const { return undo_pos_ > 0; }
  bool can_redo() const { return undo_pos_ < history_.size(); }
  bool undo();
  bool redo();

  /// Writes the drawing (JSON, atomically: the previous file survives any
  /// failure). Empty: default_save_path(). Refuses an *.svg path.
  void save(const std::string& path = {});

  /// The overlay in drawing coordinates; `pixel` is the drawing size of one
  /// screen pixel (point sizes and pick radii are in pixels).
  Overlay overlay(const ShadingOverlayFlags& flags, double pixel) const;

 private:
  /// One undo step: a curve (curve >= 0), a region's fill, a layer's style
  /// or a whole layer (curves added or deleted).
  struct Edit {
    enum class Kind { Curve, RegionFill, LayerStyle, Layer };
    Kind kind = Kind::Curve;
    int layer = 0, curve = 0;  ///< curve: the curve's or the region's index
    offset::DrawingCurve before, after;
    std::optional<shading::Layer> layer_before, layer_after;  ///< Kind::Layer, RegionFill, LayerStyle
  };
  void apply(int layer, int curve, const offset::DrawingCurve& target);
  /// Brings the drawing to one side of `e` (`forward`: after, else before).
  void apply_edit(const Edit& e, bool forward);
  void record(int layer, int curve, offset::DrawingCurve before, bool merge = false);
  /// Records an edit of any kind already applied; `merge` joins the previous
  /// step when it is of the same kind on the same element.
  void push_edit(Edit e, bool merge);
  const offset::DrawingCurve& curve_of(const ShadingSelection& s) const;

  void adopt(std::unique_ptr<shading::Scene> scene, const std::filesystem::path& path, bool svg, Warnings warnings);
  void render_over();                                // shading_over.cpp
  shading::ShadingDrawing drawing_as_read() const;   // shading_over.cpp: over(), the ground restored

  /// The photo, the drawing's ground as read (per layer: background, region
  /// fills and opacities) and the latest result (shading_over.cpp).
  struct Over;
  std::shared_ptr<Over> over_;
  std::unique_ptr<shading::Scene> scene_;
  std::string path_;
  bool svg_ = false, dirty_ = false;
  Warnings warnings_;
  ShadingSelection selection_;
  std::vector<Edit> history_;
  size_t undo_pos_ = 0;
  size_t saved_pos_ = 0;
  struct Preview {
    int point = 0;
    Vec2 to{};
    offset::DrawingCurve before;
  };
  std::optional<Preview> preview_;
  std::optional<Edit> pending_check_;  ///< the last applied edit, undone if render() fails
  ShadingUpdate update_;
};

}  // namespace surf2d::viewer
