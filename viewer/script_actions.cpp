// The --script language (script.h) and what each action does
// (detail/viewer.h): one table, one row per action with its name, the fields
// it takes and its handler. parse_script() checks a script against the same
// table. docs/edits.md describes every action for users.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "viewer/detail/viewer.h"

namespace surf2d::viewer {
namespace detail {

struct ScriptActions {
  using Handler = void (*)(Viewer&, const ActionCall&);
  struct Row {
    const char* name;
    std::vector<std::string> fields;  ///< besides "action"
    Handler run;
  };
  static const std::vector<Row>& table();

  static void need_doc(const Viewer& v, const ActionCall& a) {
    if (!v.doc_.loaded()) throw ArgumentError(a.where + ": no mesh is open");
  }
  static void need_selection(const Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    if (v.selected_ < 0) throw ArgumentError(a.where + ": no vertex is selected (use \"select\")");
  }
  static const char* redraw_name(RedrawStats::Kind k) {
    return k == RedrawStats::Kind::Full ? "full" : k == RedrawStats::Kind::Partial ? "partial" : "none";
  }

  // --- the document -------------------------------------------------------
  static void open(Viewer& v, const ActionCall& a) { v.open_file(a.need("path").get<std::string>()); }
  static void save(Viewer& v, const ActionCall& a) { v.save(a.j.value("path", std::string())); }
  static void set_levels(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    v.set_levels(a.need("levels").get<int>());
  }
  static void set_level(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    const int l = a.need("level").get<int>();
    if (l < 0 || l > v.doc_.levels())
      throw ArgumentError(a.where + ": level " + std::to_string(l) + " outside 0.." + std::to_string(v.doc_.levels()));
    v.set_edit_level(l);
  }
  static void set_scheme(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    const auto sc = parse_scheme(a.need("scheme").get<std::string>());
    if (!sc) throw ArgumentError(a.where + ": scheme must be \"ternary\", \"binary\" or \"catmull-clark\"");
    v.set_scheme(*sc);
  }

  // --- edits --------------------------------------------------------------
  static void select(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    if (a.j.contains("level")) v.set_edit_level(a.j["level"].get<int>());
    const int vertex = a.need("vertex").get<int>();
    const int n = v.doc_.eval().topology(v.edit_level_).num_vertices;
    if (vertex < 0 || vertex >= n)
      throw ArgumentError(a.where + ": level " + std::to_string(v.edit_level_) + " has no vertex " +
                          std::to_string(vertex) + " (it has " + std::to_string(n) + ")");
    v.selected_ = vertex;
    v.changed();
  }
  static void move(Viewer& v, const ActionCall& a) {
    need_selection(v, a);
    v.doc_.move_vertex(v.edit_level_, v.selected_, a.vec2("delta"));
    v.changed();
  }
  static void set_color(Viewer& v, const ActionCall& a) {
    need_selection(v, a);
    const auto c = parse_hex_color(a.need("color").get<std::string>());
    if (!c) throw ArgumentError(a.where + ": malformed colour (use \"#rrggbb\")");
    const std::string mode = a.j.value("mode", "offset");
    if (mode != "offset" && mode != "pin") throw ArgumentError(a.where + ": mode must be \"offset\" or \"pin\"");
    v.doc_.set_color(v.edit_level_, v.selected_, *c, mode == "pin" ? ColorEditMode::Pin : ColorEditMode::Offset);
    v.changed();
  }
  static void clear_color(Viewer& v, const ActionCall& a) {
    need_selection(v, a);
    v.doc_.clear_color(v.edit_level_, v.selected_);
    v.changed();
  }
  static void set_weight(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    v.doc_.set_weight(a.need("from").get<int>(), a.need("to").get<int>(), a.need("d").get<double>());
    v.changed();
  }
  /// A corner sharpness: a number >= 0 or "inf".
  static double sharpness_field(const ActionCall& a, const char* key, double fallback) {
    if (!a.j.contains(key)) return fallback;
    const auto& f = a.j[key];
    if (f.is_string() && f.get<std::string>() == "inf") return kInfiniteSharpness;
    if (!f.is_number() || !(f.get<double>() >= 0))
      throw ArgumentError(a.where + ": \"" + key + "\" must be a number >= 0 or \"inf\"");
    return f.get<double>();
  }
  static void set_corner(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    int vertex = -1;
    if (a.j.contains("vertex")) {
      vertex = a.j["vertex"].get<int>();
    } else {
      need_selection(v, a);
      if (v.edit_level_ != 0)
        throw ArgumentError(a.where + ": corners are set on control vertices: select a vertex on level 0, or give "
                            "\"vertex\"");
      vertex = v.selected_;
    }
    v.doc_.set_corner(vertex, sharpness_field(a, "sharpness", kInfiniteSharpness));
    v.changed();
  }
  static void mark_corners(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    v.doc_.mark_boundary_corners(a.need("angle").get<double>(), sharpness_field(a, "sharpness", kInfiniteSharpness));
    v.changed();
  }
  static void undo(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    v.doc_.undo();
    v.changed();
  }
  static void redo(Viewer& v, const ActionCall& a) {
    need_doc(v, a);
    v.doc_.redo();
    v.changed();
  }

  // --- the view and the window --------------------------------------------
  static void screenshot(Viewer& v, const ActionCall& a) {
    std::optional<int> w, h;
    if (a.j.contains("width")) w = a.j["width"].get<int>();
    if (a.j.contains("height")) h = a.j["height"].get<int>();
    if (a.j.value("ui", false))
      v.pending_ui_shot_ = a.need("path").get<std::string>();
    else if (a.j.value("cache", false))
      v.pending_cache_shot_ = a.need("path").get<std::string>();
    else
      v.screenshot(a.need("path").get<std::string>(), w, h, a.j.value("view", std::string("window")),
                   a.j.value("overlays", false));
  }
  static void show(Viewer& v, const ActionCall& a) {
    v.show_surface_ = a.j.value("surface", v.show_surface_);
    v.show_wire_ = a.j.value("wireframe", v.show_wire_);
    v.show_folds_ = a.j.value("folds", v.show_folds_);
    v.show_weights_ = a.j.value("weights", v.show_weights_);
    v.changed();
  }
  static void fit(Viewer& v, const ActionCall&) { v.fit_view(); }
  static void zoom(Viewer& v, const ActionCall& a) {
    Vec2 at{v.camera_.width / 2.0, v.camera_.height / 2.0};
    if (a.j.contains("at")) at = a.vec2("at");
    v.camera_.zoom_about(at, a.need("factor").get<double>());
  }
  static void pan(Viewer& v, const ActionCall& a) { v.camera_.pan(a.vec2("delta")); }
  static void request_close(Viewer& v, const ActionCall&) {
    v.window_->request_close();  // as the window manager's close button does
  }
  static void answer_close(Viewer& v, const ActionCall& a) { v.answer_close(a.need("answer").get<std::string>()); }

  // --- the run ------------------------------------------------------------
  static void wait(Viewer& v, const ActionCall& a) { v.wait_frames_ = std::max(0, a.need("frames").get<int>()); }
  static void stats(Viewer& v, const ActionCall& a) {
    // Of the previous frame (the one that applied the previous action).
    const UpdateStats st = v.doc_.loaded() ? v.doc_.eval().last_update() : UpdateStats{};
    const RedrawStats& rd = v.renderer_->last_redraw();
    auto status_kb = [](const char* key) {
      std::ifstream in("/proc/self/status");
      std::string line;
      while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::strlen(key));
      return 0L;
    };
    std::cerr << "surf2d-view: stats"
              << (a.j.contains("label") ? " [" + a.j["label"].get<std::string>() + "]" : std::string()) << ": frame "
              << v.frame_ms_ << " ms (avg " << v.frame_avg_ms_ << "), update " << st.milliseconds
              << " ms (positions from level " << st.position_from << ", colours from level " << st.color_from
              << "), upload " << v.upload_ms_ << " ms, redraw " << redraw_name(rd.kind) << " " << rd.width << "x"
              << rd.height << " px, " << rd.triangles << " of " << v.renderer_->surface_triangles() / 3
              << " triangles drawn, " << rd.uploaded_vertices << " vertices uploaded; memory: rss "
              << status_kb("VmRSS:") / 1024 << " MB, peak " << status_kb("VmHWM:") / 1024 << " MB, renderer tables "
              << v.renderer_->cpu_bytes() / (1024 * 1024) << " MB\n";
  }
  static void expect(Viewer& v, const ActionCall& a) {
    const auto& j = a.j;
    const Document& doc = v.doc_;
    std::string failure;
    if (j.contains("error_contains")) {
      const std::string want = j["error_contains"].get<std::string>();
      if (v.error_.find(want) == std::string::npos)
        failure = "expected an error containing \"" + want + "\", the last error is \"" + v.error_ + "\"";
    }
    if (j.value("no_error", false) && !v.error_.empty()) failure = "expected no error, got \"" + v.error_ + "\"";
    if (j.contains("dirty") && (!doc.loaded() || doc.dirty() != j["dirty"].get<bool>()))
      failure = std::string("expected dirty = ") + (j["dirty"].get<bool>() ? "true" : "false");
    if (j.contains("edits") && (!doc.loaded() || doc.edits().size() != j["edits"].get<int>()))
      failure = "expected " + std::to_string(j["edits"].get<int>()) + " edits, have " +
                std::to_string(doc.loaded() ? doc.edits().size() : 0);
    if (j.contains("selected") && v.selected_ != j["selected"].get<int>())
      failure = "expected vertex " + std::to_string(j["selected"].get<int>()) + " selected, have " +
                std::to_string(v.selected_);
    if (j.contains("level") && v.edit_level_ != j["level"].get<int>())
      failure = "expected edit level " + std::to_string(j["level"].get<int>());
    if (j.contains("levels") && (!doc.loaded() || doc.levels() != j["levels"].get<int>()))
      failure = "expected " + std::to_string(j["levels"].get<int>()) + " levels";
    if (j.contains("problems") && (!doc.loaded() || static_cast<int>(doc.problems().size()) != j["problems"].get<int>()))
      failure = "expected " + std::to_string(j["problems"].get<int>()) + " problems";
    if (j.contains("redraw")) {  // what the previous frame's redraw was: "full", "partial" or "none"
      const std::string have = redraw_name(v.renderer_->last_redraw().kind);
      if (have != j["redraw"].get<std::string>())
        failure = "expected a " + j["redraw"].get<std::string>() + " redraw in the previous frame, it was " + have;
    }
    if (j.contains("close_prompt") && v.close_prompt_open_ != j["close_prompt"].get<bool>())
      failure = std::string("expected the close prompt ") + (v.close_prompt_open_ ? "closed" : "open");
    if (j.contains("corners") &&
        (!doc.loaded() || static_cast<int>(doc.control().corners.size()) != j["corners"].get<int>()))
      failure = "expected " + std::to_string(j["corners"].get<int>()) + " corners, have " +
                std::to_string(doc.loaded() ? doc.control().corners.size() : 0);
    if (j.contains("scheme") && (!doc.loaded() || to_string(doc.options().scheme) != j["scheme"].get<std::string>()))
      failure = "expected scheme " + j["scheme"].get<std::string>();
    if (!failure.empty()) {
      std::cerr << "surf2d-view: " << a.where << ": " << failure << "\n";
      v.exit_code_ = 1;
      v.quit_ = true;
    }
  }
  static void quit(Viewer& v, const ActionCall& a) {
    if (v.doc_.loaded() && v.doc_.dirty() && !a.j.value("discard", false)) {
      std::cerr << "surf2d-view: " << a.where << ": unsaved changes; save first or pass \"discard\": true\n";
      v.exit_code_ = 1;
    }
    v.quit_ = true;
  }
};

const std::vector<ScriptActions::Row>& ScriptActions::table() {
  static const std::vector<Row> rows = {
      {"open", {"path"}, &open},
      {"save", {"path"}, &save},
      {"set_levels", {"levels"}, &set_levels},
      {"set_level", {"level"}, &set_level},
      {"set_scheme", {"scheme"}, &set_scheme},
      {"select", {"vertex", "level"}, &select},
      {"move", {"delta"}, &move},
      {"set_color", {"color", "mode"}, &set_color},
      {"clear_color", {}, &clear_color},
      {"set_weight", {"from", "to", "d"}, &set_weight},
      {"set_corner", {"vertex", "sharpness"}, &set_corner},
      {"mark_corners", {"angle", "sharpness"}, &mark_corners},
      {"undo", {}, &undo},
      {"redo", {}, &redo},
      {"screenshot", {"path", "width", "height", "view", "overlays", "ui", "cache"}, &screenshot},
      {"show", {"surface", "wireframe", "folds", "weights"}, &show},
      {"fit", {}, &fit},
      {"zoom", {"factor", "at"}, &zoom},
      {"pan", {"delta"}, &pan},
      {"request_close", {}, &request_close},
      {"answer_close", {"answer"}, &answer_close},
      {"wait", {"frames"}, &wait},
      {"stats", {"label"}, &stats},
      {"expect",
       {"error_contains", "no_error", "dirty", "edits", "selected", "level", "levels", "problems", "close_prompt",
        "scheme", "redraw", "corners"},
       &expect},
      {"quit", {"discard"}, &quit},
  };
  return rows;
}

void Viewer::run_action(const ScriptAction& a) {
  const ActionCall call{a.args, "script action " + std::to_string(a.index) + " (" + a.name + ")"};
  const auto& rows = ScriptActions::table();
  const auto row = std::find_if(rows.begin(), rows.end(), [&](const ScriptActions::Row& r) { return a.name == r.name; });
  try {
    if (row != rows.end()) row->run(*this, call);  // (parse_script admits only the table's names)
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "surf2d-view: " << call.where << ": wrong field type: " << e.what() << "\n";
    exit_code_ = 2;
    quit_ = true;
  } catch (const std::exception& e) {
    report_error(e.what());  // shown in the window; the script goes on
  }
}

void Viewer::run_script_step() {
  if (!scripted_ || quit_) return;
  if (wait_frames_ > 0) {
    --wait_frames_;
    return;
  }
  if (script_next_ < script_.size()) run_action(script_[script_next_++]);
}

}  // namespace detail

const std::vector<ScriptActionSpec>& script_action_specs() {
  static const std::vector<ScriptActionSpec> specs = [] {
    std::vector<ScriptActionSpec> s;
    for (const auto& row : detail::ScriptActions::table()) s.push_back({row.name, row.fields});
    return s;
  }();
  return specs;
}

}  // namespace surf2d::viewer
