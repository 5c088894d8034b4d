#include "viewer/document.h"

#include <cctype>

#include "core/file_kind.h"
#include "edits/mesh_file.h"
#include "halfedge/corners.h"
#include "halfedge/detail/text_scan.h"
#include "halfedge/validate.h"
#include "offset/control_mesh.h"
#ifdef SURF2D_VIEWER_HAVE_INTERCHANGE
#include "interchange/layers.h"
#include "interchange/svg_import.h"
#endif

namespace surf2d::viewer {

#ifdef SURF2D_VIEWER_HAVE_INTERCHANGE
namespace {

/// True for the names whose content may be another tool's dialect.
bool may_be_foreign(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".off" || ext == ".obj" || ext == ".svg";
}

}  // namespace
#endif

void Document::open(const std::filesystem::path& path, Warnings* warnings) {
#ifdef SURF2D_VIEWER_HAVE_INTERCHANGE
  // The research tools' dialects and SVG mesh gradients (interchange/): read
  // as surf2d meshes; saving writes NAME.gmesh.json beside the file, never
  // over it (the dialect cannot hold weights and edits as we do).
  if (may_be_foreign(path)) {
    const std::string text = detail::read_file_bytes(path);
    const FileKind kind = detect_file_kind(text);
    if (kind == FileKind::LiengOff || kind == FileKind::FashObj || kind == FileKind::SvgMeshGradient) {
      MeshWithEdits file;
      if (kind == FileKind::SvgMeshGradient) {
        SvgMeshImport imp = import_svg_meshes(svg::parse_svg(text, path.string()));
        if (warnings) warnings->insert(warnings->end(), imp.warnings.begin(), imp.warnings.end());
        if (imp.meshes.size() != 1)
          throw InputError(path.string() + ": has " + std::to_string(imp.meshes.size()) +
                           " shapes filled with mesh gradients; the viewer opens one mesh (`surf2d render` draws "
                           "them all)");
        file = MeshWithEdits{std::move(imp.meshes[0].mesh), std::move(imp.meshes[0].edits)};
        if (imp.page.x1 > imp.page.x0 && imp.page.y1 > imp.page.y0 && imp.width > 0 && imp.height > 0)
          file.page = MeshPage{imp.page.x0, imp.page.y0, imp.page.x1, imp.page.y1, imp.width, imp.height};
      } else {
        file = parse_any_mesh(text, kind == FileKind::LiengOff ? FileFormat::Off : FileFormat::Obj, path.string(),
                              warnings);
      }
      std::filesystem::path target = path;
      target.replace_extension(".gmesh.json");
      if (warnings)
        warnings->push_back(path.string() + ": " + describe_file_kind(kind) + "; saving writes " + target.string() +
                            ", never this file");
      load(std::move(file.mesh), std::move(file.edits), target);
      page_ = file.page;
      return;
    }
  }
#endif
  MeshWithEdits file;
  try {
    file = read_mesh_with_edits(path, warnings);
  } catch (const InputError&) {
    // A file of another kind: say which (core/file_kind.h); `surf2d offset`'s
    // control meshes open coloured by height.
    const std::string text = detail::read_file_bytes(path);
    const FileKind kind = detect_file_kind(text);
    if (kind == FileKind::Unknown || kind == FileKind::GradientMesh) throw;
    if (kind != FileKind::ControlMeshes) throw InputError(wrong_kind_message(path.string(), kind, "a gradient mesh"));
    open_control_meshes(text, path, warnings);
    return;
  }
  load(std::move(file.mesh), std::move(file.edits), path);
  page_ = file.page;
}

void Document::open_control_meshes(const std::string& text, const std::filesystem::path& path, Warnings* warnings) {
  offset::HeightMesh h = offset::height_mesh(offset::parse_control_meshes(text, path.string()));
  // Per-vertex colours on the height ramp (the viewer interpolates colours;
  // `surf2d render` maps the refined height of every pixel instead).
  for (Color3& c : h.mesh.colors) c = offset::height_color(srgb_to_linear(c[0]));
  h.mesh.space = ColorSpace::SRGB;
  validate(h.mesh, path.string(), warnings);
  if (warnings)
    warnings->push_back(path.string() + ": control meshes of `surf2d offset`, coloured by height from " +
                        detail::format_double(h.lo) + " (dark violet) to " + detail::format_double(h.hi) +
                        " (yellow); saving writes a new gradient mesh, never this file");
  // Saving writes NAME.heights.gmesh.json beside it: never over the control meshes.
  std::filesystem::path target = path;
  target.replace_extension(".heights.gmesh.json");
  load(std::move(h.mesh), Edits{}, target);
}

void Document::load(Mesh mesh, Edits edits, std::filesystem::path path) {
  if (edits.empty()) {  // new edits follow the evaluation's numbering and working space
    edits.scheme = options_.scheme;
    edits.space = mesh.space;
  } else {
    options_.scheme = edits.scheme;
  }
  auto eval = std::make_unique<EditEvaluator>(std::move(mesh), std::move(edits), options_);
  eval->prepare_local_updates();  // the first edit then costs what later ones do
  eval_ = std::move(eval);
  path_ = std::move(path);
  page_.reset();
  undo_.clear();
  redo_.clear();
  undo_revisions_.clear();
  redo_revisions_.clear();
  revision_ = saved_revision_ = 0;
  drag_.reset();
}

const EditEvaluator& Document::eval() const {
  if (!eval_) throw ArgumentError("viewer: no mesh is open");
  return *eval_;
}
EditEvaluator& Document::eval_mut() {
  if (!eval_) throw ArgumentError("viewer: no mesh is open");
  return *eval_;
}

void Document::save() {
  if (path_.empty()) throw ArgumentError("viewer: the document has no file yet; use Save as");
  save_as(path_);
}

void Document::save_as(const std::filesystem::path& path) {
  write_mesh_with_edits(control(), edits(), path, page_);
  path_ = path;
  saved_revision_ = revision_;
}

void Document::set_options(const RefineOptions& options) {
  if (eval_) {  // build first: on failure nothing changes
    Mesh mesh = eval_->control();
    Edits edits = eval_->edits();
    auto eval = std::make_unique<EditEvaluator>(std::move(mesh), std::move(edits), options);
    eval->prepare_local_updates();
    eval_ = std::move(eval);
  }
  options_ = options;
}

void Document::record(Change c) {
  undo_.push_back(std::move(c));
  undo_revisions_.push_back(next_revision_++);
  revision_ = undo_revisions_.back();
  redo_.clear();
  redo_revisions_.clear();
}

void Document::apply(const Change& c, bool forward) {
  EditEvaluator& e = eval_mut();
  if (c.kind == Change::Kind::Edit) {
    e.set_edit(c.level, c.vertex, forward ? c.after : c.before);
  } else if (c.kind == Change::Kind::Weights) {
    e.set_weights(forward ? c.weights_after : c.weights_before);
  } else {
    e.set_corners(forward ? c.corners_after : c.corners_before);
    e.prepare_local_updates();  // a fresh evaluation: the next edit costs what later ones do
  }
}

void Document::set_edit(int level, int vertex, const VertexEdit& edit, const std::string& label) {
  Change c;
  c.kind = Change::Kind::Edit;
  c.level = level;
  c.vertex = vertex;
  c.before = edits().get(level, vertex);
  c.after = edit;
  c.label = label + " L" + std::to_string(level) + " V" + std::to_string(vertex);
  if (c.before == c.after) return;
  apply(c, true);  // throws for a missing target before anything is recorded
  record(std::move(c));
}

void Document::move_vertex(int level, int vertex, Vec2 delta) {
  VertexEdit e = edits().get(level, vertex);
  e.move = e.move + delta;
  set_edit(level, vertex, e, "move");
}

void Document::set_color(int level, int vertex, const Color3& srgb, ColorEditMode mode) {
  set_edit(level, vertex, color_edit(eval(), level, vertex, srgb, mode), mode == ColorEditMode::Pin ? "pin" : "colour");
}

void Document::clear_color(int level, int vertex) {
  VertexEdit e = edits().get(level, vertex);
  e.color_mode = ColorEditMode::None;
  e.color_offset = {0, 0, 0};
  e.pin = {0, 0, 0};
  set_edit(level, vertex, e, "clear colour");
}

void Document::set_weight(int from, int to, double d) {
  Mesh probe = control();
  set_weight_checked(probe, from, to, d);
  Change c;
  c.kind = Change::Kind::Weights;
  c.weights_before = control().weights;
  c.weights_after = probe.weights;
  c.label = "weight " + std::to_string(from) + "->" + std::to_string(to);
  if (c.weights_before == c.weights_after) return;
  apply(c, true);
  record(std::move(c));
}

void Document::change_corners(std::map<int, double> after, std::string label) {
  Change c;
  c.kind = Change::Kind::Corners;
  c.corners_before = control().corners;
  c.corners_after = std::move(after);
  c.label = std::move(label);
  if (c.corners_before == c.corners_after) return;
  apply(c, true);  // throws for a bad vertex or sharpness before anything is recorded
  record(std::move(c));
}

void Document::set_corner(int vertex, double sharpness) {
  const int n = control().num_vertices();
  if (vertex < 0 || vertex >= n)
    throw ArgumentError("viewer: the control mesh has no vertex " + std::to_string(vertex) + " (it has " +
                        std::to_string(n) + "); corners are set on level 0");
  if (!(sharpness >= 0))
    throw ArgumentError("viewer: a corner sharpness is a number >= 0 or inf (0 removes the corner)");
  std::map<int, double> corners = control().corners;
  if (sharpness == 0) corners.erase(vertex);
  else corners[vertex] = sharpness;
  change_corners(std::move(corners), (sharpness == 0 ? "smooth V" : "corner V") + std::to_string(vertex));
}

int Document::mark_boundary_corners(double max_angle_degrees, double sharpness) {
  Mesh probe = control();
  const int changed = surf2d::mark_boundary_corners(probe, max_angle_degrees, sharpness);
  if (changed > 0) change_corners(probe.corners, "corners below " + detail::format_double(max_angle_degrees) + " deg");
  return changed;
}

void Document::begin_drag() {
  DragState s;
  s.edits = edits();
  s.weights = control().weights;
  drag_ = std::move(s);
}

void Document::drag_move(int level, int vertex, Vec2 total_delta) {
  if (!drag_) begin_drag();
  drag_->level = level;
  drag_->vertex = vertex;
  VertexEdit e = drag_->edits.get(level, vertex);
  e.move = e.move + total_delta;
  eval_mut().set_edit(level, vertex, e);
}

void Document::drag_weight(int from, int to, double d) {
  if (!drag_) begin_drag();
  drag_->weights_changed = true;
  const double c = clamp_weight(control(), from, to, d);
  eval_mut().set_weight(from, to, c);
}

void Document::end_drag(const std::string& label) {
  if (!drag_) return;
  DragState s = std::move(*drag_);
  drag_.reset();
  Change c;
  if (s.weights_changed) {
    c.kind = Change::Kind::Weights;
    c.weights_before = s.weights;
    c.weights_after = control().weights;
    c.label = label;
    if (c.weights_before != c.weights_after) record(std::move(c));
  } else if (s.level >= 0) {
    c.kind = Change::Kind::Edit;
    c.level = s.level;
    c.vertex = s.vertex;
    c.before = s.edits.get(s.level, s.vertex);
    c.after = edits().get(s.level, s.vertex);
    c.label = label + " L" + std::to_string(s.level) + " V" + std::to_string(s.vertex);
    if (!(c.before == c.after)) record(std::move(c));
  }
}

void Document::undo() {
  if (undo_.empty()) return;
  Change c = std::move(undo_.back());
  undo_.pop_back();
  const long long rev = undo_revisions_.back();
  undo_revisions_.pop_back();
  apply(c, false);
  redo_.push_back(std::move(c));
  redo_revisions_.push_back(rev);
  revision_ = undo_revisions_.empty() ? 0 : undo_revisions_.back();
}

void Document::redo() {
  if (redo_.empty()) return;
  Change c = std::move(redo_.back());
  redo_.pop_back();
  const long long rev = redo_revisions_.back();
  redo_revisions_.pop_back();
  apply(c, true);
  undo_.push_back(std::move(c));
  undo_revisions_.push_back(rev);
  revision_ = rev;
}

}  // namespace surf2d::viewer
