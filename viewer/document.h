#pragma once
// The viewer's document: a control mesh with its multi-resolution edits, the
// evaluation (edits/evaluator.h), undo/redo of every edit and the file it
// came from. No OpenGL here (unit-testable).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "edits/edits.h"
#include "edits/evaluator.h"
#include "edits/mesh_file.h"
#include "halfedge/mesh.h"
#include "subdivide/refine.h"

namespace surf2d::viewer {

/// One undoable change: the edit of one target, the control weights or the
/// control corners (corner sharpness per vertex).
struct Change {
  enum class Kind { Edit, Weights, Corners } kind = Kind::Edit;
  int level = 0, vertex = 0;
  VertexEdit before, after;
  std::map<std::pair<int, int>, double> weights_before, weights_after;
  std::map<int, double> corners_before, corners_after;
  std::string label;  ///< for the history panel ("move L2 V17")
};

class Document {
 public:
  Document() = default;

  /// Loads a mesh file (every format surf2d reads) with its edits. On failure
  /// throws and leaves the current document untouched.
  void open(const std::filesystem::path& path, Warnings* warnings = nullptr);
  /// `surf2d offset`'s control meshes (`text`, read from `path`) as a gradient
  /// mesh coloured by height (offset::height_colour); its save path is
  /// NAME.heights.gmesh.json, so saving never replaces the control meshes.
  void open_control_meshes(const std::string& text, const std::filesystem::path& path, Warnings* warnings);
  /// Starts a document from a mesh in memory (no file yet).
  void load(Mesh mesh, Edits edits, std::filesystem::path path = {});
  bool loaded() const { return eval_ != nullptr; }

  /// Saves atomically to the current path (ArgumentError when there is none).
  void save();
  /// Saves atomically to `path` and makes it the current path.
  void save_as(const std::filesystem::path& path);
  const std::filesystem::path& path() const { return path_; }
  /// True when there are changes since the last open or save.
  bool dirty() const { return revision_ != saved_revision_; }

  /// Refinement options of the evaluation (levels, scheme, ...). Changing
  /// them re-evaluates; edits are kept (those that no longer apply are
  /// reported in problems()).
  const RefineOptions& options() const { return options_; }
  void set_options(const RefineOptions& options);
  int levels() const { return options_.levels; }

  const EditEvaluator& eval() const;
  /// Marks the evaluator's pending result change as consumed (the viewer
  /// calls it after uploading the change; see ResultChange in edits/evaluator.h).
  void clear_result_change() { eval_mut().clear_result_change(); }
  const Mesh& control() const { return eval().control(); }
  const Edits& edits() const { return eval().edits(); }
  const Warnings& problems() const { return eval().problems(); }

  // --- edits (each one undoable) -----------------------------------------
  /// Adds `delta` to the move of (level, vertex).
  void move_vertex(int level, int vertex, Vec2 delta);
  /// Colours (level, vertex): Pin, or an Offset such that the vertex takes
  /// `srgb` at its level (color_edit()).
  void set_color(int level, int vertex, const Color3& srgb, ColorEditMode mode);
  /// Removes the colour edit of (level, vertex).
  void clear_color(int level, int vertex);
  /// Replaces the whole edit of (level, vertex).
  void set_edit(int level, int vertex, const VertexEdit& edit, const std::string& label = "edit");
  /// Sets the weight d_(from,to) (checked: set_weight_checked()).
  void set_weight(int from, int to, double d);
  /// Sets the corner sharpness of control vertex `vertex` (0: smooth, i.e.
  /// no corner; fractional: semi-sharp; kInfiniteSharpness: the surface
  /// passes through the vertex). Re-evaluates every level
  /// (EditEvaluator::set_corners). Throws ArgumentError for a vertex outside
  /// the control mesh or a negative or NaN sharpness, changing nothing.
  void set_corner(int vertex, double sharpness);
  /// Marks the outline's corners as `surf2d ... --corners ANGLE` does
  /// (halfedge/corners.h mark_boundary_corners): every boundary vertex of
  /// valence 2 or whose angle is below `max_angle_degrees` gets `sharpness`
  /// unless it has a larger one. One undoable step; returns how many
  /// vertices changed (0: nothing recorded).
  int mark_boundary_corners(double max_angle_degrees, double sharpness = kInfiniteSharpness);

  /// Interactive drags: begin_drag() remembers the state, the drag_* calls
  /// update the evaluation without recording, end_drag() records one change.
  void begin_drag();
  void drag_move(int level, int vertex, Vec2 total_delta);  ///< move = move at begin + total_delta
  void drag_weight(int from, int to, double d);             ///< clamped (clamp_weight())
  void end_drag(const std::string& label);
  bool dragging() const { return drag_.has_value(); }

  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  void undo();
  void redo();
  const std::vector<Change>& history() const { return undo_; }

 private:
  void apply(const Change& c, bool forward);
  void record(Change c);
  void change_corners(std::map<int, double> after, std::string label);
  EditEvaluator& eval_mut();

  std::unique_ptr<EditEvaluator> eval_;
  RefineOptions options_;
  std::filesystem::path path_;
  std::optional<MeshPage> page_;  // the page the mesh came from (an SVG's): kept by saving
  std::vector<Change> undo_, redo_;
  long long revision_ = 0, saved_revision_ = 0, next_revision_ = 1;
  std::vector<long long> undo_revisions_, redo_revisions_;
  struct DragState {
    Edits edits;
    std::map<std::pair<int, int>, double> weights;
    int level = -1, vertex = -1;
    bool weights_changed = false;
  };
  std::optional<DragState> drag_;
};

}  // namespace surf2d::viewer
