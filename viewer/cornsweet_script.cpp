// The Cornsweet mode's --script actions (detail/cornsweet_viewer.h): one
// table of name, fields and handler; each handler does what the panel, the
// brush or the keys do.
#include <cmath>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "viewer/cornsweet_viewer.h"
#include "viewer/detail/cornsweet_viewer.h"

namespace surf2d::viewer {
namespace detail {

struct CornsweetViewer::Actions {
  using Row = mode::ActionRow<CornsweetViewer>;
  static const std::vector<Row>& table();

  static BrushRole role(const ActionCall& a, BrushRole fallback) {
    if (!a.j.contains("role")) return fallback;
    BrushRole r;
    if (!parse_brush_role(a.j["role"].get<std::string>(), &r))
      throw ArgumentError(a.where + ": \"role\" must be \"edge\", \"barrier\", \"raise\" or \"lower\" (texture)");
    return r;
  }
  static void stroke(CornsweetViewer& v, const ActionCall& a) {
    // as painting it with the mouse does (points in photo pixels)
    PaintedStroke s;
    s.role = role(a, v.role_);
    s.width = a.j.value("width", static_cast<double>(v.brush_));
    const auto& pts = a.need("points");
    if (!pts.is_array() || pts.empty()) throw ArgumentError(a.where + ": \"points\" must be a list of [x, y]");
    for (const auto& p : pts) {
      if (!p.is_array() || p.size() != 2) throw ArgumentError(a.where + ": \"points\" must be a list of [x, y]");
      s.points.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    v.session_.add_stroke(std::move(s));
    v.changed();
  }
  static void erase(CornsweetViewer& v, const ActionCall& a) {
    const int n = v.session_.erase(a.vec2("at"), 0.5 * a.j.value("width", static_cast<double>(v.brush_)));
    if (n) v.changed();
    std::cerr << "surf2d-view: erased " << n << " stroke(s)\n";
  }
  static void brush(CornsweetViewer& v, const ActionCall& a) {
    v.role_ = role(a, v.role_);
    v.brush_ = static_cast<float>(a.j.value("width", static_cast<double>(v.brush_)));
    v.eraser_ = a.j.value("eraser", v.eraser_);
    v.overlay_dirty_ = true;
  }
  static void set(CornsweetViewer& v, const ActionCall& a) {
    CornsweetSettings s = v.session_.settings();
    s.lambda = a.j.value("lambda", s.lambda);
    s.weight = a.j.value("weight", s.weight);
    if (a.j.contains("sigma")) {
      const auto& j = a.j["sigma"];
      s.sigma = j.is_string() && (j == "inf" || j == "infinity") ? HUGE_VAL : j.get<double>();
    }
    if (a.j.contains("channel")) {
      const auto ch = strokes::parse_channel(a.j["channel"].get<std::string>());
      if (!ch) throw ArgumentError(a.where + ": \"channel\" must be luminance, grey, rgb, chroma or saturation");
      s.channel = *ch;
    }
    v.session_.set_settings(s);
    v.changed();
  }
  static void undo(CornsweetViewer& v, const ActionCall&) {
    if (v.session_.undo()) v.changed();
  }
  static void redo(CornsweetViewer& v, const ActionCall&) {
    if (v.session_.redo()) v.changed();
  }
  static void save(CornsweetViewer& v, const ActionCall& a) {
    if (a.j.contains("strokes")) v.save_strokes(a.j["strokes"].get<std::string>());
    if (a.j.contains("result")) v.save_result(a.j["result"].get<std::string>());
    if (!a.j.contains("strokes") && !a.j.contains("result"))
      throw ArgumentError(a.where + ": give \"strokes\" (an .svg) and / or \"result\" (a picture)");
  }
  static void export_curves(CornsweetViewer& v, const ActionCall& a) {
    strokes::ShadingCurveOptions o;
    o.height = a.j.value("height", o.height);
    o.extent = a.j.value("extent", o.extent);
    v.export_curves(a.need("path").get<std::string>(), o);
  }
  static void load_strokes(CornsweetViewer& v, const ActionCall& a) { v.load_strokes(a.need("path").get<std::string>()); }
  static void screenshot(CornsweetViewer& v, const ActionCall& a) {
    const std::string path = a.need("path").get<std::string>();
    v.pending_window_shot_ = path;  // the window as shown (overlay and panel), at the end of this frame
  }
  static void show(CornsweetViewer& v, const ActionCall& a) {
    v.show_.before = a.j.value("before", v.show_.before);
    v.show_.strokes = a.j.value("strokes", v.show_.strokes);
    v.show_.curves = a.j.value("curves", v.show_.curves);
    v.show_.meshes = a.j.value("meshes", v.show_.meshes);
    v.picture_dirty_ = v.overlay_dirty_ = true;
  }
  static void view(CornsweetViewer& v, const ActionCall& a) {
    v.camera_.fit(mode::view_rect(a));
    v.overlay_dirty_ = true;
  }
  static void fit(CornsweetViewer& v, const ActionCall&) { v.fit(); }
  static void wait(CornsweetViewer& v, const ActionCall& a) { v.script_.wait_frames = mode::wait_frames(a); }
  static void stats(CornsweetViewer& v, const ActionCall& a) {
    // of the update after the previous action
    const strokes::PipelineUpdate& u = v.session_.last_update();
    std::cerr << "surf2d-view: stats" << mode::stats_label(a)
              << ": update " << v.update_ms_ << " ms (pipeline " << u.total_ms << ": snap " << u.snap_ms << ", chains "
              << u.chains_ms << ", texture " << u.texture_ms << ", meshes " << u.meshes_ms << ", side map " << u.sides_ms
              << ", surfaces "
              << u.surfaces_ms << ", D " << u.render_ms << ", finish " << u.finish_ms << ", output " << u.output_ms
              << "), " << u.strokes_snapped << " stroke(s) snapped, " << u.strokes_kept << " kept"
              << (u.chains ? ", chains redone" : "") << (u.texture ? ", T redone" : "")
              << (u.meshes ? ", meshes redone" : "") << "; per-pixel stages "
              << (u.local ? "local: D on " + std::to_string(u.render_pixels) + " px, finish and output on " +
                                std::to_string(u.finish_pixels) + " px"
                          : std::string("on the whole photo"))
              << "; upload " << v.upload_ms_ << " ms, frame " << v.frame_ms_ << " ms\n";
  }
  static void expect(CornsweetViewer& v, const ActionCall& a) {
    const auto& j = a.j;
    mode::Expectation x(a, v.error_);
    auto fail = [&](const std::string& f) { x.fail(f); };
    const strokes::PipelineUpdate& u = v.session_.last_update();
    if (j.contains("strokes") && v.session_.stroke_count() != j["strokes"].get<int>())
      fail("expected " + std::to_string(j["strokes"].get<int>()) + " strokes, there are " +
           std::to_string(v.session_.stroke_count()));
    if (j.contains("curves") && (!v.session_.has_result() ||
                                 static_cast<int>(v.session_.result().r.curves.curves.size()) != j["curves"].get<int>()))
      fail("expected " + std::to_string(j["curves"].get<int>()) + " curves, there are " +
           (v.session_.has_result() ? std::to_string(v.session_.result().r.curves.curves.size()) : "none (no result)"));
    if (j.contains("snapped") && u.strokes_snapped != j["snapped"].get<int>())
      fail("expected the last update to snap " + std::to_string(j["snapped"].get<int>()) + " stroke(s), it snapped " +
           std::to_string(u.strokes_snapped));
    if (j.contains("meshes") && u.meshes != j["meshes"].get<bool>())
      fail(std::string("expected the last update ") + (j["meshes"].get<bool>() ? "to" : "not to") +
           " redo the control meshes");
    if (j.contains("dirty") && v.session_.strokes_dirty() != j["dirty"].get<bool>())
      fail(std::string("expected unsaved strokes = ") + (j["dirty"].get<bool>() ? "true" : "false"));
    x.finish(&v.exit_code_, &v.quit_);
  }
  static void quit(CornsweetViewer& v, const ActionCall& a) {
    mode::quit(a, v.session_.strokes_dirty(), "strokes", &v.exit_code_, &v.quit_);
  }
};

const std::vector<CornsweetViewer::Actions::Row>& CornsweetViewer::Actions::table() {
  static const std::vector<Row> rows = {
      {"stroke", {"role", "width", "points"}, &stroke},
      {"erase", {"at", "width"}, &erase},
      {"brush", {"role", "width", "eraser"}, &brush},
      {"set", {"lambda", "sigma", "weight", "channel"}, &set},
      {"undo", {}, &undo},
      {"redo", {}, &redo},
      {"save", {"strokes", "result"}, &save},
      {"load_strokes", {"path"}, &load_strokes},
      {"export_curves", {"path", "height", "extent"}, &export_curves},
      {"screenshot", {"path"}, &screenshot},
      {"show", {"before", "strokes", "curves", "meshes"}, &show},
      {"view", {"rect"}, &view},
      {"fit", {}, &fit},
      {"wait", {"frames"}, &wait},
      {"stats", {"label"}, &stats},
      {"expect", {"error_contains", "no_error", "strokes", "curves", "snapped", "meshes", "dirty"}, &expect},
      {"quit", {"discard"}, &quit},
  };
  return rows;
}

void CornsweetViewer::run_script_step() {
  mode::script_step(*this, Actions::table(), script_, &exit_code_, &quit_,
                    [this](const std::string& m) { report_error(m); });  // shown in the window; the script goes on
}

}  // namespace detail

const std::vector<ScriptActionSpec>& cornsweet_script_action_specs() {
  return mode::specs_of(detail::CornsweetViewer::Actions::table());
}

}  // namespace surf2d::viewer
