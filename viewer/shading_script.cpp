// The shading mode's --script actions (detail/shading_viewer.h): one table
// of name, fields and handler; each handler does what the panel or the mouse
// does (docs/shading.md, "The viewer").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/errors.h"
#include "gradmesh/png.h"
#include "viewer/detail/shading_viewer.h"
#include "viewer/shading_viewer.h"

namespace surf2d::viewer {
namespace detail {
namespace {

int parse_side(const std::string& s, const std::string& where) {
  if (s == "left") return 0;
  if (s == "right") return 1;
  if (s == "both") return -1;
  throw ArgumentError(where + ": side must be \"left\", \"right\" or \"both\"");
}

}  // namespace

struct ShadingViewer::Actions {
  using Row = mode::ActionRow<ShadingViewer>;
  static const std::vector<Row>& table();

  static void select(ShadingViewer& v, const ActionCall& a) {
    ShadingSelection s;
    s.layer = a.j.value("layer", 0);
    s.curve = a.need("curve").get<int>();
    s.point = a.j.value("point", -1);
    s.side = parse_side(a.j.value("side", std::string("both")), a.where);
    v.session_.select(s);
    v.overlay_dirty_ = true;
  }
  static void click(ShadingViewer& v, const ActionCall& a) {
    // as a click at drawing point "at" does
    const Vec2 p = a.vec2("at");
    v.session_.select(v.session_.pick(p, kPickRadius * v.camera_.units_per_pixel()));
    v.overlay_dirty_ = true;
  }
  static void set(ShadingViewer& v, const ActionCall& a) {
    AttributeChange c;
    auto num = [&](const char* k, std::optional<double>& f) {
      if (!a.j.contains(k)) return;
      if (a.j[k].is_string() && (a.j[k] == "inf" || a.j[k] == "infinity"))
        f = std::numeric_limits<double>::infinity();
      else
        f = a.j[k].get<double>();
    };
    num("extent", c.extent);
    num("height", c.height);
    num("alpha2", c.alpha2);
    num("beta2", c.beta2);
    num("alpha3", c.alpha3);
    num("beta3", c.beta3);
    num("weight", c.weight);
    if (a.j.contains("color")) {
      const auto col = parse_hex_color(a.j["color"].get<std::string>());
      if (!col) throw ArgumentError(a.where + ": malformed colour (use \"#rrggbb\")");
      c.color = *col;
    }
    v.session_.change_attributes(c, a.j.value("merge", false));
    v.edited();
  }
  static void move(ShadingViewer& v, const ActionCall& a) {
    if (!v.session_.selection().any()) throw ArgumentError(a.where + ": no curve is selected (use \"select\")");
    const int point = a.j.value("point", v.session_.selection().point);
    if (point < 0) throw ArgumentError(a.where + ": give \"point\" or select a control point");
    const auto& pts = v.session_.drawing().layers[v.session_.selection().layer].curves.curves[v.session_.selection().curve].curve.points;
    if (point >= static_cast<int>(pts.size())) throw ArgumentError(a.where + ": no point " + std::to_string(point));
    Vec2 to = a.j.contains("to") ? a.vec2("to") : Vec2{pts[point].x + a.vec2("delta").x, pts[point].y + a.vec2("delta").y};
    v.session_.move_point(point, to);
    v.edited();
  }
  static void insert_point(ShadingViewer& v, const ActionCall& a) {
    const int after = a.j.value("after", v.session_.selection().point);
    if (after < 0) throw ArgumentError(a.where + ": give \"after\" or select a control point");
    v.session_.insert_point(after);
    v.edited();
  }
  static void delete_point(ShadingViewer& v, const ActionCall& a) {
    const int point = a.j.value("point", v.session_.selection().point);
    if (point < 0) throw ArgumentError(a.where + ": give \"point\" or select a control point");
    v.session_.delete_point(point);
    v.edited();
  }
  static void add_curve(ShadingViewer& v, const ActionCall& a) {
    const auto& pts = a.need("points");
    if (!pts.is_array()) throw ArgumentError(a.where + ": \"points\" must be [[x, y], ...]");
    std::vector<Vec2> points;
    for (const auto& p : pts) {
      if (!p.is_array() || p.size() != 2) throw ArgumentError(a.where + ": each point must be [x, y]");
      points.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    v.session_.add_curve(a.j.value("layer", 0), points, a.j.value("closed", false));
    v.edited();
  }
  static void delete_curve(ShadingViewer& v, const ActionCall& a) {
    if (a.j.contains("curve")) v.session_.select({a.j.value("layer", 0), a.need("curve").get<int>(), -1, -1});
    v.session_.delete_curve();
    v.edited();
  }
  static void region(ShadingViewer& v, const ActionCall& a) {
    const int l = a.j.value("layer", 0), r = a.need("region").get<int>();
    const auto& layers = v.session_.drawing().layers;
    if (l < 0 || l >= static_cast<int>(layers.size()) || r < 0 || r >= static_cast<int>(layers[l].regions.size()))
      throw ArgumentError(a.where + ": no region " + std::to_string(r) + " in layer " + std::to_string(l));
    const shading::Region& reg = layers[l].regions[r];
    Color3 fill = reg.fill;
    if (a.j.contains("fill")) {
      const auto col = parse_hex_color(a.j["fill"].get<std::string>());
      if (!col) throw ArgumentError(a.where + ": malformed colour (use \"#rrggbb\")");
      fill = *col;
    }
    v.session_.set_region_fill(l, r, fill, a.j.value("opacity", reg.opacity), a.j.value("merge", false));
    v.edited();
  }
  static void layer(ShadingViewer& v, const ActionCall& a) {
    const int l = a.j.value("layer", 0);
    const auto& layers = v.session_.drawing().layers;
    if (l < 0 || l >= static_cast<int>(layers.size()))
      throw ArgumentError(a.where + ": no layer " + std::to_string(l) + " (the drawing has " +
                          std::to_string(layers.size()) + ")");
    shading::Blend blend = layers[l].blend;
    if (a.j.contains("blend")) {
      const std::string b = a.j["blend"].get<std::string>();
      if (b == "normal") blend = shading::Blend::Normal;
      else if (b == "multiply") blend = shading::Blend::Multiply;
      else if (b == "screen") blend = shading::Blend::Screen;
      else throw ArgumentError(a.where + ": blend '" + b + "': use normal, multiply or screen");
    }
    v.session_.set_layer_style(l, blend, a.j.value("opacity", layers[l].opacity), a.j.value("merge", false));
    v.edited();
  }
  static void undo(ShadingViewer& v, const ActionCall&) {
    if (v.session_.undo()) v.edited();
  }
  static void redo(ShadingViewer& v, const ActionCall&) {
    if (v.session_.redo()) v.edited();
  }
  static void save(ShadingViewer& v, const ActionCall& a) { v.save(a.j.value("path", std::string())); }
  static void save_result(ShadingViewer& v, const ActionCall& a) {
    v.session_.render();  // (the picture is made in the frame after an edit)
    v.save_result(a.need("path").get<std::string>());
  }
  static void screenshot(ShadingViewer& v, const ActionCall& a) {
    const std::string path = a.need("path").get<std::string>();
    if (a.j.value("window", false)) {
      v.pending_window_shot_ = path;  // the window as shown (overlay and panel), at the end of this frame
      return;
    }
    if (v.session_.over()) {  // the photo with the shading, as `surf2d shade --over` writes it
      v.session_.render();
      v.session_.save_result(path);
      std::cerr << "surf2d-view: picture " << path << " (over the photo)\n";
      return;
    }
    // The picture itself, as `surf2d shade` would write it for this view and size.
    v.session_.set_view(v.camera_.view, v.camera_.width, v.camera_.height);
    write_png(v.session_.render(), path, a.j.value("bits", 8));
    char view[200];
    std::snprintf(view, sizeof view, "%.17g,%.17g,%.17g,%.17g", v.camera_.view.x0, v.camera_.view.y0,
                  v.camera_.view.x1, v.camera_.view.y1);
    std::cerr << "surf2d-view: picture " << path << " (" << v.camera_.width << "x" << v.camera_.height << ") view "
              << view << "\n";
  }
  static void show(ShadingViewer& v, const ActionCall& a) {
    v.show_.curves = a.j.value("curves", v.show_.curves);
    v.show_.points = a.j.value("points", v.show_.points);
    v.show_.meshes = a.j.value("meshes", v.show_.meshes);
    v.show_.falloff = a.j.value("falloff", v.show_.falloff);
    v.overlay_dirty_ = true;
  }
  static void view(ShadingViewer& v, const ActionCall& a) { v.camera_.fit(mode::view_rect(a)); }
  static void fit(ShadingViewer& v, const ActionCall&) { v.fit(); }
  static void zoom(ShadingViewer& v, const ActionCall& a) { mode::zoom(v.camera_, a); }
  static void pan(ShadingViewer& v, const ActionCall& a) { v.camera_.pan(a.vec2("delta")); }
  static void wait(ShadingViewer& v, const ActionCall& a) { v.script_.wait_frames = mode::wait_frames(a); }
  static void stats(ShadingViewer& v, const ActionCall& a) {
    // Of the previous frame's picture update (the one after the previous action).
    const shading::FrameStats& st = v.session_.scene().stats();
    std::cerr << "surf2d-view: stats" << mode::stats_label(a)
              << ": picture " << v.render_ms_ << " ms (" << (v.last_.remeshed ? "meshed, " : "") << "mesh "
              << st.mesh_ms << ", surfaces " << st.surface_ms << ", sums " << st.raster_ms << ", flat " << st.flat_ms
              << ", composition " << st.composite_ms << "; cpu " << st.total_cpu_ms << "), " << v.last_.surfaces_updated
              << " of " << v.last_.surfaces_total << " surfaces, " << v.last_.recomposed.width << "x"
              << v.last_.recomposed.height << " px recomposed, " << v.uploaded_px_ << " px uploaded in " << v.upload_ms_
              << " ms, frame " << v.frame_ms_ << " ms\n";
  }
  static void expect(ShadingViewer& v, const ActionCall& a) {
    const auto& j = a.j;
    mode::Expectation x(a, v.error_);
    auto fail = [&](const std::string& f) { x.fail(f); };
    if (j.contains("dirty") && v.session_.dirty() != j["dirty"].get<bool>())
      fail(std::string("expected dirty = ") + (j["dirty"].get<bool>() ? "true" : "false"));
    if (j.contains("remeshed") && v.last_.remeshed != j["remeshed"].get<bool>())
      fail(std::string("expected the previous picture update ") + (j["remeshed"].get<bool>() ? "to" : "not to") +
           " mesh again");
    if (j.contains("max_surfaces_updated") && v.last_.surfaces_updated > j["max_surfaces_updated"].get<int>())
      fail("expected at most " + std::to_string(j["max_surfaces_updated"].get<int>()) + " surfaces updated, " +
           std::to_string(v.last_.surfaces_updated) + " were");
    if (j.contains("max_recomposed_fraction")) {
      const double f = static_cast<double>(v.last_.recomposed.width) * v.last_.recomposed.height /
                       (static_cast<double>(v.camera_.width) * v.camera_.height);
      if (f > j["max_recomposed_fraction"].get<double>())
        fail("expected at most " + std::to_string(j["max_recomposed_fraction"].get<double>()) +
             " of the picture recomposed, " + std::to_string(f) + " was");
    }
    if (j.contains("selected")) {
      const auto& s = j["selected"];
      const ShadingSelection& have = v.session_.selection();
      const int want_point = s.size() > 2 ? s[2].get<int>() : -1;
      if (!(s.is_array() && s.size() >= 2 && have.layer == s[0].get<int>() && have.curve == s[1].get<int>() &&
            have.point == want_point))
        fail("expected selected " + s.dump() + ", have " + v.session_.describe(have));
    }
    if (j.contains("height")) {
      const double h = v.session_.selected_attributes().height;
      if (std::abs(h - j["height"].get<double>()) > 1e-9)
        fail("expected the selection's height " + std::to_string(j["height"].get<double>()) + ", it is " +
             std::to_string(h));
    }
    x.finish(&v.exit_code_, &v.quit_);
  }
  static void quit(ShadingViewer& v, const ActionCall& a) {
    mode::quit(a, v.session_.dirty(), "changes", &v.exit_code_, &v.quit_);
  }
};

const std::vector<ShadingViewer::Actions::Row>& ShadingViewer::Actions::table() {
  static const std::vector<Row> rows = {
      {"select", {"layer", "curve", "point", "side"}, &select},
      {"click", {"at"}, &click},
      {"set", {"extent", "height", "alpha2", "beta2", "alpha3", "beta3", "weight", "color", "merge"}, &set},
      {"move", {"point", "to", "delta"}, &move},
      {"insert_point", {"after"}, &insert_point},
      {"delete_point", {"point"}, &delete_point},
      {"add_curve", {"layer", "points", "closed"}, &add_curve},
      {"delete_curve", {"layer", "curve"}, &delete_curve},
      {"region", {"layer", "region", "fill", "opacity", "merge"}, &region},
      {"layer", {"layer", "blend", "opacity", "merge"}, &layer},
      {"undo", {}, &undo},
      {"redo", {}, &redo},
      {"save", {"path"}, &save},
      {"save_result", {"path"}, &save_result},
      {"screenshot", {"path", "window", "bits"}, &screenshot},
      {"show", {"curves", "points", "meshes", "falloff"}, &show},
      {"view", {"rect"}, &view},
      {"fit", {}, &fit},
      {"zoom", {"factor", "at"}, &zoom},
      {"pan", {"delta"}, &pan},
      {"wait", {"frames"}, &wait},
      {"stats", {"label"}, &stats},
      {"expect",
       {"error_contains", "no_error", "dirty", "remeshed", "max_surfaces_updated", "max_recomposed_fraction",
        "selected", "height"},
       &expect},
      {"quit", {"discard"}, &quit},
  };
  return rows;
}

void ShadingViewer::run_script_step() {
  mode::script_step(*this, Actions::table(), script_, &exit_code_, &quit_,
                    [this](const std::string& m) { report_error(m); });  // shown in the window; the script goes on
}

}  // namespace detail

const std::vector<ScriptActionSpec>& shading_script_action_specs() {
  return mode::specs_of(detail::ShadingViewer::Actions::table());
}

}  // namespace surf2d::viewer
