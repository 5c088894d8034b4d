// The shading mode's session (shading_session.h): the drawing, the selection,
// the edits with undo / redo, saving. Its overlay is shading_overlay.cpp.
#include "viewer/shading_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cctype>
#include <map>

#include "core/errors.h"
#include "offset/drawing_json.h"
#include "shading/curve_geometry.h"
#include "shading/svg_import.h"
#include "svg/document.h"

namespace surf2d::viewer {

bool has_svg_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".svg";
}

namespace {

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

/// Same geometry and mesh-relevant keys: only per-point attributes other
/// than the extent may differ (the update is then local).
bool attributes_only(const offset::DrawingCurve& a, const offset::DrawingCurve& b) {
  if (!(a.curve.points == b.curve.points) || a.curve.corner != b.curve.corner || a.curve.closed != b.curve.closed ||
      a.kind != b.kind || a.ends != b.ends || a.enabled[0] != b.enabled[0] || a.enabled[1] != b.enabled[1] ||
      a.composition[0] != b.composition[0] || a.composition[1] != b.composition[1] || a.name != b.name)
    return false;
  for (int s = 0; s < 2; ++s) {
    if (a.attributes[s].size() != b.attributes[s].size()) return false;
    for (size_t i = 0; i < a.attributes[s].size(); ++i)
      if (!(a.attributes[s][i].extent == b.attributes[s][i].extent)) return false;
  }
  return true;
}

bool same_attributes(const offset::SideAttributes& a, const offset::SideAttributes& b) {
  return a.extent == b.extent && a.height == b.height && a.alpha2 == b.alpha2 && a.beta2 == b.beta2 &&
         a.alpha3 == b.alpha3 && a.beta3 == b.beta3 && a.weight == b.weight && a.color == b.color;
}

/// The number of control points of c; throws "WHAT: point P out of range
/// (the curve has N)" when `point` is none of them.
int check_point(const offset::DrawingCurve& c, int point, const char* what) {
  const int n = static_cast<int>(c.curve.points.size());
  if (point < 0 || point >= n)
    throw ArgumentError(std::string(what) + ": point " + std::to_string(point) + " out of range (the curve has " +
                        std::to_string(n) + ")");
  return n;
}

}  // namespace

shading::ShadingDrawing read_any_drawing(const std::filesystem::path& path, Warnings& warnings) {
  if (!has_svg_extension(path)) return shading::read_drawing(path);
  const svg::Document doc = svg::read_svg(path);
  warnings = doc.warnings;
  return shading::from_svg(doc, {}, warnings);
}

void ShadingSession::open(const std::filesystem::path& path, const shading::SceneOptions& options) {
  Warnings warnings;
  shading::ShadingDrawing d = read_any_drawing(path, warnings);
  adopt(std::make_unique<shading::Scene>(std::move(d), options), path, has_svg_extension(path), std::move(warnings));
  over_.reset();
}

void ShadingSession::adopt(std::unique_ptr<shading::Scene> scene, const std::filesystem::path& path, bool svg,
                           Warnings warnings) {
  scene_ = std::move(scene);
  path_ = path.string();
  svg_ = svg;
  warnings_ = std::move(warnings);
  selection_ = {};
  history_.clear();
  undo_pos_ = saved_pos_ = 0;
  dirty_ = false;
  preview_.reset();
  pending_check_.reset();
  update_ = {};
}

std::string ShadingSession::default_save_path() const {
  if (!svg_) return path_;
  std::filesystem::path p(path_);
  p.replace_extension(".json");
  return p.string();
}

View ShadingSession::default_view() const {
  if (over_) return {0, 0, double(scene_->width()), double(scene_->height())};
  const Box2 b = shading::default_view_box(drawing());
  return {b.x0, b.y0, b.x1, b.y1};
}

void ShadingSession::set_view(const View& view, int width, int height) {
  if (over_) return;  // the photo's pixels
  if (scene_->width() == width && scene_->height() == height && scene_->view().x0 == view.x0 &&
      scene_->view().y0 == view.y0 && scene_->view().x1 == view.x1 && scene_->view().y1 == view.y1)
    return;
  scene_->set_view(view, width, height);
}

const Image& ShadingSession::render() {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Image& image = scene_->render();
    if (over_) render_over();
    pending_check_.reset();
    const shading::FrameStats& st = scene_->stats();
    update_.remeshed = st.layers_meshed > 0;
    update_.surfaces_updated = st.surfaces_updated;
    update_.surfaces_total = st.surfaces_total;
    update_.recomposed = st.recomposed;
    update_.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return image;
  } catch (const InputError&) {
    // The last edit made the drawing unrenderable: take it back (it stays
    // out of the history) and report.
    if (!pending_check_) throw;
    const Edit e = *pending_check_;
    pending_check_.reset();
    apply_edit(e, false);
    if (undo_pos_ > 0 && history_[undo_pos_ - 1].kind == e.kind && history_[undo_pos_ - 1].layer == e.layer &&
        history_[undo_pos_ - 1].curve == e.curve) {
      history_.erase(history_.begin() + static_cast<std::ptrdiff_t>(undo_pos_) - 1);
      --undo_pos_;
      if (saved_pos_ > undo_pos_ && saved_pos_ != std::numeric_limits<size_t>::max()) saved_pos_ = undo_pos_;
    }
    dirty_ = undo_pos_ != saved_pos_;
    throw;
  }
}

void ShadingSession::select(const ShadingSelection& s) {
  if (!s.any()) {
    selection_ = {};
    return;
  }
  const auto& layers = drawing().layers;
  if (s.layer < 0 || s.layer >= static_cast<int>(layers.size()))
    throw ArgumentError("select: layer " + std::to_string(s.layer) + " out of range (the drawing has " +
                        std::to_string(layers.size()) + ")");
  const auto& curves = layers[s.layer].curves.curves;
  if (s.curve >= static_cast<int>(curves.size()))
    throw ArgumentError("select: curve " + std::to_string(s.curve) + " out of range (" +
                        layers[s.layer].label(s.layer) + " has " + std::to_string(curves.size()) + ")");
  if (s.point >= static_cast<int>(curves[s.curve].curve.points.size()))
    throw ArgumentError("select: point " + std::to_string(s.point) + " out of range (curve " + std::to_string(s.curve) +
                        " has " + std::to_string(curves[s.curve].curve.points.size()) + ")");
  if (s.side > 1) throw ArgumentError("select: side must be \"left\", \"right\" or \"both\"");
  selection_ = s;
  if (selection_.point < -1) selection_.point = -1;
  if (selection_.side < -1) selection_.side = -1;
}

const offset::DrawingCurve& ShadingSession::curve_of(const ShadingSelection& s) const {
  return drawing().layers.at(s.layer).curves.curves.at(s.curve);
}

std::string ShadingSession::describe(const ShadingSelection& s) const {
  if (!s.any()) return "nothing selected";
  const shading::Layer& l = drawing().layers.at(s.layer);
  std::string d = (drawing().layers.size() > 1 ? l.label(s.layer) + "." : std::string()) +
                  l.curves.curves.at(s.curve).label(s.curve);
  if (l.roles.at(s.curve) == shading::CurveRole::Outline) d += " (outline)";
  if (s.point >= 0) d += " point " + std::to_string(s.point);
  d += s.side == 0 ? ", left side" : s.side == 1 ? ", right side" : ", both sides";
  return d;
}

ShadingSelection ShadingSession::pick(Vec2 p, double radius) const {
  const auto& layers = drawing().layers;
  double best = radius;
  ShadingSelection found;
  for (int l = static_cast<int>(layers.size()) - 1; l >= 0; --l) {
    const auto& curves = layers[l].curves.curves;
    for (int c = 0; c < static_cast<int>(curves.size()); ++c)
      for (int i = 0; i < static_cast<int>(curves[c].curve.points.size()); ++i) {
        const Vec2 q = curves[c].curve.points[i];
        const double d = std::hypot(q.x - p.x, q.y - p.y);
        if (d <= best) {
          best = d;
          found = {l, c, i, -1};
        }
      }
    if (found.any()) return found;
  }
  for (int l = static_cast<int>(layers.size()) - 1; l >= 0; --l) {
    const auto& curves = layers[l].curves.curves;
    const std::vector<int>& levels = scene_->curve_levels(l);
    for (int c = 0; c < static_cast<int>(curves.size()); ++c) {
      const int lev = c < static_cast<int>(levels.size()) ? levels[c] : 3;
      const std::vector<Vec2> line = shading::limit_polyline(curves[c].curve, lev);
      const size_t n = line.size();
      const size_t segs = curves[c].curve.closed ? n : (n > 0 ? n - 1 : 0);
      for (size_t k = 0; k < segs; ++k) {
        const double d = segment_distance(p, line[k], line[(k + 1) % n]);
        if (d <= best) {
          best = d;
          found = {l, c, -1, -1};
        }
      }
    }
    if (found.any()) return found;
  }
  return found;
}

offset::SideAttributes ShadingSession::selected_attributes() const {
  if (!selection_.any()) return {};
  const offset::DrawingCurve& c = curve_of(selection_);
  const int side = std::max(0, selection_.side);
  const int point = std::max(0, selection_.point);
  return c.attributes[side].at(point);
}

void ShadingSession::apply(int layer, int curve, const offset::DrawingCurve& target) {
  const offset::DrawingCurve current = drawing().layers.at(layer).curves.curves.at(curve);
  if (attributes_only(current, target)) {
    for (int s = 0; s < 2; ++s)
      for (size_t i = 0; i < target.attributes[s].size(); ++i)
        if (!same_attributes(current.attributes[s][i], target.attributes[s][i]))
          scene_->set_attributes(layer, curve, s, static_cast<int>(i), target.attributes[s][i]);
  } else {
    scene_->set_curve(layer, curve, target);
  }
}

void ShadingSession::apply_edit(const Edit& e, bool forward) {
  switch (e.kind) {
    case Edit::Kind::Curve:
      apply(e.layer, e.curve, forward ? e.after : e.before);
      return;
    case Edit::Kind::RegionFill: {
      const shading::Region& r = (forward ? *e.layer_after : *e.layer_before).regions.at(e.curve);
      scene_->set_region_fill(e.layer, e.curve, r.fill, r.opacity);
      return;
    }
    case Edit::Kind::LayerStyle: {
      const shading::Layer& l = forward ? *e.layer_after : *e.layer_before;
      scene_->set_layer_style(e.layer, l.blend, l.opacity);
      return;
    }
    case Edit::Kind::Layer:
      scene_->set_layer(e.layer, forward ? *e.layer_after : *e.layer_before);
      return;
  }
}

void ShadingSession::push_edit(Edit e, bool merge) {
  if (merge && undo_pos_ > 0 && undo_pos_ == history_.size() && saved_pos_ != undo_pos_ &&
      history_.back().kind == e.kind && history_.back().layer == e.layer && history_.back().curve == e.curve) {
    // one step from the first state to the latest (a slider being dragged)
    Edit& last = history_.back();
    e.before = last.before;
    e.layer_before = last.layer_before;
    last = e;
    pending_check_ = std::move(e);
    return;
  }
  history_.resize(undo_pos_);
  if (saved_pos_ > undo_pos_) saved_pos_ = std::numeric_limits<size_t>::max();  // unreachable now
  history_.push_back(std::move(e));
  ++undo_pos_;
  dirty_ = undo_pos_ != saved_pos_;
  pending_check_ = history_.back();
}

void ShadingSession::record(int layer, int curve, offset::DrawingCurve before, bool merge) {
  Edit e;
  e.kind = Edit::Kind::Curve;
  e.layer = layer;
  e.curve = curve;
  e.after = drawing().layers[layer].curves.curves[curve];
  if (merge && undo_pos_ > 0 && undo_pos_ == history_.size() && saved_pos_ != undo_pos_ &&
      history_.back().kind == Edit::Kind::Curve && history_.back().layer == layer && history_.back().curve == curve) {
    // (the pending check undoes only this change if the render fails)
    history_.back().after = e.after;
    e.before = std::move(before);
    pending_check_ = std::move(e);
    return;
  }
  e.before = std::move(before);
  push_edit(std::move(e), false);
}

void ShadingSession::insert_point(int after) {
  if (!selection_.any()) throw ArgumentError("no curve is selected");
  const offset::DrawingCurve before = curve_of(selection_);
  const int n = check_point(before, after, "insert point");
  if (!before.curve.closed && after == n - 1)
    throw ArgumentError("insert point: point " + std::to_string(after) +
                        " is the open curve's last point; insert after an earlier point, or move the end point");
  offset::DrawingCurve target = before;
  const Vec2 a = before.curve.points[after], b = before.curve.points[(after + 1) % n];
  const auto at = static_cast<std::ptrdiff_t>(after + 1);
  target.curve.points.insert(target.curve.points.begin() + at, Vec2{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
  target.curve.corner.insert(target.curve.corner.begin() + at, false);
  for (auto& side : target.attributes) side.insert(side.begin() + at, side[after]);
  apply(selection_.layer, selection_.curve, target);  // validates (too close to a neighbour: InputError, unchanged)
  record(selection_.layer, selection_.curve, before);
  selection_.point = after + 1;
}

void ShadingSession::delete_point(int point) {
  if (!selection_.any()) throw ArgumentError("no curve is selected");
  const offset::DrawingCurve before = curve_of(selection_);
  const int n = check_point(before, point, "delete point");
  const int least = before.curve.closed ? 3 : 2;
  if (n <= least)
    throw ArgumentError("delete point: " + std::string(before.curve.closed ? "a closed" : "an open") + " curve keeps at least " +
                        std::to_string(least) + " control points; delete the curve instead");
  offset::DrawingCurve target = before;
  const auto at = static_cast<std::ptrdiff_t>(point);
  target.curve.points.erase(target.curve.points.begin() + at);
  target.curve.corner.erase(target.curve.corner.begin() + at);
  for (auto& side : target.attributes) side.erase(side.begin() + at);
  apply(selection_.layer, selection_.curve, target);
  record(selection_.layer, selection_.curve, before);
  selection_.point = -1;
}

void ShadingSession::add_curve(int layer, const std::vector<Vec2>& points, bool closed) {
  const auto& layers = drawing().layers;
  if (layer < 0 || layer >= static_cast<int>(layers.size()))
    throw ArgumentError("add curve: layer " + std::to_string(layer) + " out of range (the drawing has " +
                        std::to_string(layers.size()) + ")");
  const size_t least = closed ? 3 : 2;
  if (points.size() < least)
    throw ArgumentError("add curve: " + std::string(closed ? "a closed" : "an open") + " curve needs at least " +
                        std::to_string(least) + " control points, got " + std::to_string(points.size()));
  for (const Vec2& p : points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw ArgumentError("add curve: the points must be finite");
  Edit e;
  e.kind = Edit::Kind::Layer;
  e.layer = layer;
  e.curve = -1;
  e.layer_before = layers[layer];
  shading::Layer target = layers[layer];
  offset::DrawingCurve c;
  c.curve.points = points;
  c.curve.corner.assign(points.size(), false);
  c.curve.closed = closed;
  offset::SideAttributes a;  // §5.4: e = 3 % of the image diagonal, h = 20, the bevel shape
  const View v = default_view();
  a.extent = drawing().default_extent > 0 ? drawing().default_extent : 0.03 * std::hypot(v.x1 - v.x0, v.y1 - v.y0);
  a.height = 20;
  for (auto& side : c.attributes) side.assign(points.size(), a);
  target.curves.curves.push_back(std::move(c));
  target.roles.push_back(shading::CurveRole::Curve);
  scene_->set_layer(layer, target);  // validates: unchanged on error
  e.layer_after = std::move(target);
  push_edit(std::move(e), false);
  selection_ = {layer, static_cast<int>(drawing().layers[layer].curves.curves.size()) - 1, -1, -1};
}

void ShadingSession::delete_curve() {
  if (!selection_.any()) throw ArgumentError("no curve is selected");
  const int l = selection_.layer, c = selection_.curve;
  const shading::Layer& layer = drawing().layers.at(l);
  for (int r = 0; r < static_cast<int>(layer.regions.size()); ++r) {
    bool uses = false;
    for (const shading::CurveRef& ref : layer.regions[r].boundary) uses = uses || ref.curve == c;
    for (const shading::Loop& hole : layer.regions[r].holes)
      for (const shading::CurveRef& ref : hole) uses = uses || ref.curve == c;
    if (uses)
      throw InputError("delete curve: " + layer.curves.curves[c].label(c) + " bounds " + layer.regions[r].label(r) +
                       "; the region would lose its outline (edit the region in the drawing file first)");
  }
  Edit e;
  e.kind = Edit::Kind::Layer;
  e.layer = l;
  e.curve = -1;
  e.layer_before = layer;
  shading::Layer target = layer;
  target.curves.curves.erase(target.curves.curves.begin() + c);
  target.roles.erase(target.roles.begin() + c);
  for (shading::Region& r : target.regions) {  // later curves move down by one
    for (shading::CurveRef& ref : r.boundary)
      if (ref.curve > c) --ref.curve;
    for (shading::Loop& hole : r.holes)
      for (shading::CurveRef& ref : hole)
        if (ref.curve > c) --ref.curve;
  }
  if (target.curves.curves.empty() && drawing().layers.size() == 1)
    throw InputError("delete curve: it is the drawing's only curve (a drawing keeps at least one)");
  scene_->set_layer(l, target);
  e.layer_after = std::move(target);
  push_edit(std::move(e), false);
  selection_ = {};
}

void ShadingSession::set_region_fill(int layer, int region, const Color3& fill, double opacity, bool merge) {
  const auto& layers = drawing().layers;
  if (layer < 0 || layer >= static_cast<int>(layers.size()))
    throw ArgumentError("region: layer " + std::to_string(layer) + " out of range (the drawing has " +
                        std::to_string(layers.size()) + ")");
  const auto& regions = layers[layer].regions;
  if (region < 0 || region >= static_cast<int>(regions.size()))
    throw ArgumentError("region: region " + std::to_string(region) + " out of range (" + layers[layer].label(layer) +
                        " has " + std::to_string(regions.size()) + ")");
  for (const float v : fill)
    if (!(v >= 0 && v <= 1)) throw InputError("region: the fill's channels must be in [0, 1]");
  if (!(opacity >= 0 && opacity <= 1)) throw InputError("region: opacity " + std::to_string(opacity) + " is not in [0, 1]");
  if (over_)
    throw ArgumentError("region: regions are not painted over a photograph (only the shading curves' heights are "
                        "applied); open the drawing without --over to change its fills");
  if (regions[region].fill == fill && regions[region].opacity == opacity) return;
  Edit e;
  e.kind = Edit::Kind::RegionFill;
  e.layer = layer;
  e.curve = region;
  e.layer_before = layers[layer];
  scene_->set_region_fill(layer, region, fill, opacity);
  e.layer_after = drawing().layers[layer];
  push_edit(std::move(e), merge);
}

void ShadingSession::set_layer_style(int layer, shading::Blend blend, double opacity, bool merge) {
  const auto& layers = drawing().layers;
  if (layer < 0 || layer >= static_cast<int>(layers.size()))
    throw ArgumentError("layer: layer " + std::to_string(layer) + " out of range (the drawing has " +
                        std::to_string(layers.size()) + ")");
  if (layers[layer].blend == blend && layers[layer].opacity == opacity) return;
  Edit e;
  e.kind = Edit::Kind::LayerStyle;
  e.layer = layer;
  e.curve = -1;
  e.layer_before = layers[layer];
  scene_->set_layer_style(layer, blend, opacity);
  e.layer_after = drawing().layers[layer];
  push_edit(std::move(e), merge);
}

void ShadingSession::change_attributes(const AttributeChange& change, bool merge) {
  if (!selection_.any()) throw ArgumentError("no curve is selected");
  if (change.empty()) return;
  const offset::DrawingCurve before = curve_of(selection_);
  offset::DrawingCurve target = before;
  const int n = static_cast<int>(before.curve.points.size());
  for (int s = 0; s < 2; ++s) {
    if (selection_.side >= 0 && s != selection_.side) continue;
    for (int i = 0; i < n; ++i) {
      if (selection_.point >= 0 && i != selection_.point) continue;
      offset::SideAttributes& a = target.attributes[s][i];
      if (change.extent) a.extent = *change.extent;
      if (change.height) a.height = *change.height;
      if (change.alpha2) a.alpha2 = *change.alpha2;
      if (change.beta2) a.beta2 = *change.beta2;
      if (change.alpha3) a.alpha3 = *change.alpha3;
      if (change.beta3) a.beta3 = *change.beta3;
      if (change.weight) a.weight = *change.weight;
      if (change.color) a.color = *change.color;
      // checked before anything changes (the scene checks again)
      offset::json_io::check_attributes(a,
                                        drawing().layers[selection_.layer].label(selection_.layer) + "." +
                                            before.label(selection_.curve) + ".points[" + std::to_string(i) + "]." +
                                            (s == 0 ? "left" : "right"),
                                        drawing().source);
    }
  }
  bool changed = false;
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < n; ++i) changed = changed || !same_attributes(before.attributes[s][i], target.attributes[s][i]);
  if (!changed) return;
  apply(selection_.layer, selection_.curve, target);
  record(selection_.layer, selection_.curve, before, merge);
}

void ShadingSession::preview_move(int point, Vec2 to) {
  if (!selection_.any()) throw ArgumentError("no curve is selected");
  const offset::DrawingCurve& c = curve_of(selection_);
  if (point < 0 || point >= static_cast<int>(c.curve.points.size()))
    throw ArgumentError("move: point " + std::to_string(point) + " out of range");
  if (!std::isfinite(to.x) || !std::isfinite(to.y)) throw ArgumentError("move: the position must be finite");
  if (!preview_) preview_ = Preview{point, to, c};
  preview_->point = point;
  preview_->to = to;
}

void ShadingSession::end_move() {
  if (!preview_) return;
  const Preview p = *preview_;
  preview_.reset();
  offset::DrawingCurve target = p.before;
  if (target.curve.points[p.point] == p.to) return;
  target.curve.points[p.point] = p.to;
  apply(selection_.layer, selection_.curve, target);  // validates (crossing curves: InputError, unchanged)
  record(selection_.layer, selection_.curve, p.before);
}

void ShadingSession::move_point(int point, Vec2 to) {
  preview_move(point, to);
  end_move();
}

bool ShadingSession::undo() {
  if (!can_undo() || preview_) return false;
  const Edit& e = history_[undo_pos_ - 1];
  apply_edit(e, false);
  --undo_pos_;
  if (e.kind == Edit::Kind::Layer) selection_ = {};
  if (selection_.any() && selection_.point >= static_cast<int>(curve_of(selection_).curve.points.size()))
    selection_.point = -1;  // (curve indices of the layer changed)
  dirty_ = undo_pos_ != saved_pos_;
  pending_check_.reset();
  return true;
}

bool ShadingSession::redo() {
  if (!can_redo() || preview_) return false;
  const Edit& e = history_[undo_pos_];
  apply_edit(e, true);
  ++undo_pos_;
  if (e.kind == Edit::Kind::Layer) selection_ = {};
  if (selection_.any() && selection_.point >= static_cast<int>(curve_of(selection_).curve.points.size()))
    selection_.point = -1;
  dirty_ = undo_pos_ != saved_pos_;
  pending_check_.reset();
  return true;
}

void ShadingSession::save(const std::string& path) {
  const std::string target = path.empty() ? default_save_path() : path;
  if (has_svg_extension(target))
    throw ArgumentError("save " + target +
                        ": shading drawings are saved as JSON (docs/drawing.md); an SVG is never overwritten — "
                        "give a *.json path");
  shading::write_drawing(over_ ? drawing_as_read() : drawing(), target);
  if (path.empty() || std::filesystem::path(target) == std::filesystem::path(default_save_path())) {
    saved_pos_ = undo_pos_;
    dirty_ = false;
  }
}

}  // namespace surf2d::viewer
