// What the user can do to the document and the view (detail/viewer.h), from
// the panels, the keyboard and scripts alike: open, save, refinement levels
// and scheme, the edit level, fitting the view, screenshots, the answer to
// the unsaved-changes prompt. Failures are shown, never fatal.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "gradmesh/png.h"
#include "gradmesh/view.h"
#include "viewer/detail/viewer.h"

namespace surf2d::viewer::detail {

void Viewer::report_error(const std::string& message) {
  error_ = message;
  error_popup_ = true;
  std::cerr << "surf2d-view: error: " << message << "\n";
}

void Viewer::open_file(const std::string& path) {
  Warnings w;
  try {
    doc_.open(path, &w);
  } catch (const std::exception& e) {
    report_error(e.what());  // the previous document stays open
    return;
  }
  warnings_ = w;
  for (const auto& line : w) std::cerr << "surf2d-view: warning: " << path << ": " << line << "\n";
  for (const auto& line : doc_.problems()) std::cerr << "surf2d-view: warning: " << path << ": " << line << "\n";
  std::snprintf(path_buffer_, sizeof path_buffer_, "%s", path.c_str());
  std::snprintf(save_as_buffer_, sizeof save_as_buffer_, "%s", path.c_str());
  selected_ = -1;
  edit_level_ = std::min(edit_level_, doc_.levels());
  error_.clear();
  changed();
  topology_dirty_ = true;
  camera_fitted_ = false;
  window_->set_title("surf2d view: " + path);
}

void Viewer::save(const std::string& path) {
  if (!doc_.loaded()) return report_error("nothing to save: no mesh is open");
  try {
    if (path.empty())
      doc_.save();
    else
      doc_.save_as(path);
    std::snprintf(save_as_buffer_, sizeof save_as_buffer_, "%s", doc_.path().string().c_str());
    window_->set_title("surf2d view: " + doc_.path().string());
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

void Viewer::fit_view() {
  if (!doc_.loaded()) return;
  try {
    camera_.fit(default_view(doc_.control()));
    camera_fitted_ = true;
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

void Viewer::set_levels(int levels) {
  RefineOptions o = doc_.options();
  o.levels = std::clamp(levels, 0, 8);
  try {
    doc_.set_options(o);
  } catch (const std::exception& e) {
    return report_error(e.what());
  }
  edit_level_ = std::min(edit_level_, o.levels);
  changed();
  topology_dirty_ = true;
}

void Viewer::set_scheme(Scheme scheme) {
  RefineOptions o = doc_.options();
  if (o.scheme == scheme) return;
  o.scheme = scheme;
  try {
    doc_.set_options(o);  // edits numbered for another scheme become problems()
  } catch (const std::exception& e) {
    return report_error(e.what());
  }
  for (const auto& line : doc_.problems()) std::cerr << "surf2d-view: warning: " << line << "\n";
  selected_ = -1;
  changed();
  topology_dirty_ = true;
}

void Viewer::set_edit_level(int level) {
  const int l = std::clamp(level, 0, doc_.loaded() ? doc_.levels() : 8);
  if (l != edit_level_) selected_ = -1;
  edit_level_ = l;
  changed();
}

void Viewer::answer_close(const std::string& answer) {
  if (!close_prompt_open_) throw ArgumentError("no close prompt is open (nothing asked to close the window)");
  if (answer == "save") {
    save("");
    if (doc_.dirty()) return;  // the error is shown; the prompt stays open
    quit_ = true;
  } else if (answer == "discard") {
    quit_ = true;
  } else if (answer != "cancel") {
    throw ArgumentError("answer must be \"save\", \"discard\" or \"cancel\", got \"" + answer + "\"");
  }
  close_prompt_open_ = false;
  close_prompt_ = false;
}

void Viewer::screenshot(const std::string& path, std::optional<int> width, std::optional<int> height,
                        const std::string& view_mode, bool overlays) {
  try {
    rebuild_if_needed();
    View view = camera_.view;
    int w = camera_.width, h = camera_.height;
    if (view_mode == "fit") {
      if (!doc_.loaded()) throw ArgumentError("screenshot: no mesh is open");
      view = default_view(doc_.control());
      const ImageSize s = resolve_size(view, width, height);
      w = s.width;
      h = s.height;
    } else if (width || height) {
      // the current view, resized: keep its centre and scale
      const ImageSize s = resolve_size(view, width, height);
      w = s.width;
      h = s.height;
    }
    DrawFlags flags;
    flags.overlay = overlays;
    flags.surface = show_surface_ || !overlays;
    const Image image = renderer_->render_image(view, w, h, flags);
    write_png(image, path);
    std::cerr << "surf2d-view: screenshot " << path << " (" << w << "x" << h << ")\n";
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

}  // namespace surf2d::viewer::detail
