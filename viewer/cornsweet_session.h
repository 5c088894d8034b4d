#pragma once
// The viewer's Cornsweet mode (`surf2d view photo.jpg --cornsweet`, chapter 8)
// without OpenGL: a photograph, the strokes painted over it and the
// stroke-driven Cornsweet result (strokes/incremental.h), for the window
// (viewer/cornsweet_viewer.cpp) and for tests.
//
// Strokes. Painted strokes are polylines with a width (round caps and joins)
// and a role: edge, barrier, texture (raise) or texture (lower). Their pixels
// are those `surf2d cornsweet --strokes` reads from the saved SVG: each
// painted stroke is written as an SVG path (coordinates rounded to 1/100 px)
// and read back through strokes::svg_strokes(), so the picture shown and the
// saved strokes are one thing. Strokes opened with --strokes (an SVG or a
// colour-coded picture of the photo's size, docs/strokes.md) come first, in
// their order; they are saved as the pixel runs they cover (filled paths), so
// the saved file gives the same pixels whatever the original's format.
//
// The eraser removes every stroke it touches (a disc: a stroke with a pixel
// whose centre lies in it). Undo / redo step through stroke changes.
//
// Updates. update() reruns the pipeline, which redoes only what the change
// reaches (strokes/incremental.h): a new edge stroke is thinned and snapped
// alone, the others' snapping is kept; a texture stroke changes T and the
// heights, not the meshes; lambda changes only the heights. The result equals
// `surf2d cornsweet PHOTO -o OUT --strokes SAVED.svg --lambda L --sigma S
// --weight W` bit for bit (tests/viewer/test_cornsweet_session.cpp).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/memory_limit.h"
#include "photo/photo.h"
#include "strokes/incremental.h"
#include "strokes/shading_curves.h"
#include "strokes/stroke_set.h"

namespace surf2d::viewer {

/// What the brush paints. TextureLower is a texture stroke of strength -1.
enum class BrushRole { Edge, Barrier, TextureRaise, TextureLower };
const char* brush_role_name(BrushRole r);
/// "edge", "barrier", "texture" / "raise", "lower" (and "texture-raise",
/// "texture-lower"); false for anything else.
bool parse_brush_role(const std::string& s, BrushRole* role);

struct PaintedStroke {
  BrushRole role = BrushRole::Edge;
  double width = 16;         ///< diameter in photo pixels
  std::vector<Vec2> points;  ///< photo pixels (rounded to 1/100 px)
};

struct CornsweetSettings {
  double lambda = 1;          ///< --lambda
  double sigma = HUGE_VAL;    ///< --sigma (inf: as far as the shapes allow)
  double weight = 0.8;        ///< --weight
  strokes::Channel channel = strokes::Channel::Luminance;
  int threads = 0;
};

class CornsweetSession {
 public:
  CornsweetSession();
  ~CornsweetSession();
  CornsweetSession(CornsweetSession&&) noexcept;
  CornsweetSession& operator=(CornsweetSession&&) noexcept;
  /// Reads the photo (EXIF orientation applied) and, if given, a stroke set
  /// of its size; computes the photo-wide stages. Throws InputError /
  /// IoError naming the file and what to do (a stroke set of another size,
  /// an unreadable file, a photo whose pipeline would need more memory than
  /// core/memory_limit.h allows: estimated from its header before anything is
  /// decoded, as the `surf2d` commands do); on a throw the session is unchanged.
  void open(const std::string& photo_path, const std::string& strokes_path = {}, const CornsweetSettings& s = {});
  /// The peak memory of open() and the updates on a width x height photo
  /// (measured: kBytesPerPixel, see the .cpp), with its parts.
  static MemoryEstimate memory_estimate(int width, int height);
  /// Bytes per photo pixel the session keeps and its updates use at their peak.
  static constexpr double kBytesPerPixel = 300;
  bool loaded() const { return pipeline_ != nullptr; }
  /// Replaces the opened strokes by a stroke file (as open() reads it); one
  /// undo step. Throws as open() does, leaving the strokes unchanged.
  void load_strokes(const std::string& path);

  const photo::Photo& photo() const { return photo_; }
  const std::string& photo_path() const { return photo_path_; }
  int width() const { return photo_.width; }
  int height() const { return photo_.height; }

  // strokes
  /// Adds a painted stroke (points rounded to 1/100 px, clipped to nothing:
  /// a stroke covering no pixel is refused with ArgumentError). One undo step.
  void add_stroke(PaintedStroke s);
  /// Removes every stroke with a pixel centre within `radius` of `at`;
  /// returns how many. One undo step when any.
  int erase(Vec2 at, double radius);
  bool undo();
  bool redo();
  /// Opened strokes followed by painted ones, in painting order.
  int stroke_count() const;
  const std::vector<PaintedStroke>& painted() const { return state_.painted; }
  /// Strokes of a role (edge, barrier, texture), without copying the set.
  int count(strokes::Role role) const;
  /// The stroke set the pipeline runs on (as the saved SVG reads).
  strokes::StrokeSet stroke_set() const;
  /// The saved SVG's text.
  std::string strokes_svg() const;

  // settings (sliders)
  const CornsweetSettings& settings() const { return settings_; }
  void set_settings(const CornsweetSettings& s);

  /// Reruns what changed; returns what it did. Errors of the pipeline are
  /// thrown as InputError naming the photo (the strokes stay: move or erase
  /// the stroke that made it fail).
  const strokes::PipelineUpdate& update();
  /// The last update's result (update() first).
  const strokes::Result& result() const;
  bool has_result() const { return result_ != nullptr; }
  const strokes::PipelineUpdate& last_update() const { return pipeline_->last_update(); }

  /// Atomic saves: the strokes as SVG, the result (update() first) in the
  /// extension's format with the photo's metadata, as `surf2d cornsweet`
  /// writes it. Throw IoError / ArgumentError naming the file.
  void save_strokes(const std::string& path);
  void save_result(const std::string& path);
  bool strokes_dirty() const { return strokes_dirty_; }
  /// The fitted curves of the edge strokes as a shading drawing (§8.1.2;
  /// strokes/shading_curves.h), written atomically: `surf2d view FILE`
  /// edits their profiles, `surf2d shade FILE --over PHOTO` applies them.
  void export_shading_curves(const std::string& path, const strokes::ShadingCurveOptions& options = {});

  /// Per pixel of the photo: 0 no stroke, else 1 + BrushRole of the topmost
  /// stroke (for the picture's tint).
  std::vector<std::uint8_t> stroke_roles() const;

 private:
  struct Entry;  // one stroke: its SVG and pixels
  struct State {
    std::vector<std::shared_ptr<const Entry>> opened;
    std::vector<PaintedStroke> painted;
    std::vector<std::shared_ptr<const Entry>> painted_entries;
  };
  std::shared_ptr<const Entry> entry_of(const PaintedStroke& s) const;
  std::vector<std::shared_ptr<const Entry>> read_stroke_file(const std::string& path) const;
  void push_undo();
  /// Undo (from undo_ to redo_) or redo (the other way): false when `from` is empty.
  bool step(std::vector<State>& from, std::vector<State>& to);

  photo::Photo photo_;
  std::string photo_path_;
  CornsweetSettings settings_;
  std::unique_ptr<strokes::Pipeline> pipeline_;
  const strokes::Result* result_ = nullptr;
  State state_;
  std::vector<State> undo_, redo_;
  bool strokes_dirty_ = false;
};

/// The SVG path text of a painted stroke (role colours, no data-surf2d-role,
/// so that edge strokes keep white halos): `<path d="M x y L ..." .../>`.
std::string painted_stroke_svg(const PaintedStroke& s);
/// A stroke's pixels as a filled SVG path of its pixel runs (the same
/// pixels read back), with its role, strength and halo colour.
std::string pixel_stroke_svg(const strokes::Stroke& s, int width);

}  // namespace surf2d::viewer
