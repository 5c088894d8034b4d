#pragma once
// Shading drawings (dissertation chapter 5; docs/drawing.md, "Shading"):
// layers, each with the curves of the drawing format (offset/drawing.h) and
// flat-colour regions bounded by closed loops of those curves, composited in
// order with the blend modes of §5.3.2. Reading is as strict as the drawing
// format's: every error names the file and the JSON path.
//
// The defaults of §5.4 fill in what nothing in the file gives (the built-in
// level of the attribute cascade): extent 3 % of the image diagonal (the
// domain's, else the curves' bounding box's), height 20, and the shape
// (P2 at outward 0.15 and full height, P3 at outward 0.4 and height 0).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "offset/drawing.h"

namespace surf2d::shading {

enum class Blend {
  Normal,    ///< f(a, b) = b
  Multiply,  ///< f(a, b) = a b (darkens; white is neutral)
  Screen,    ///< f(a, b) = 1 - (1 - a)(1 - b) (lightens; black is neutral)
};
const char* to_string(Blend b);

/// A piece of a region boundary: a curve of the layer, possibly reversed.
struct CurveRef {
  int curve = 0;
  bool reversed = false;
  friend bool operator==(const CurveRef&, const CurveRef&) = default;
};
/// A closed loop: one closed curve, or open curves joined end to start.
using Loop = std::vector<CurveRef>;

/// A flat-colour region (§5.3.2: the original image I is the regions
/// painted in order over the layer's background).
struct Region {
  std::string name;
  Color3 fill{1, 1, 1};  ///< sRGB-encoded
  double opacity = 1;    ///< [0, 1]
  Loop boundary;
  std::vector<Loop> holes;  ///< filled even-odd with the boundary
  /// "regions[2] 'face'"
  std::string label(int index) const;
};

/// What a curve of a layer is for.
enum class CurveRole {
  Curve,    ///< a shading curve: meshed (its meshes stop at every other such curve)
  Outline,  ///< only bounds regions: not meshed, may cross anything ("role": "outline")
};

struct Layer {
  std::string name;
  Blend blend = Blend::Normal;
  double opacity = 1;  ///< [0, 1]
  /// Paint under the regions, over the whole page. The bottom layer's is the
  /// page colour (default white); upper layers have none unless given
  /// (white suits multiply layers, black screen layers, Fig. 5.16).
  std::optional<Color3> background;
  /// The layer's curves (with barriers, domain, profile): meshed on their
  /// own, so curves of different layers may cross.
  offset::Drawing curves;
  /// Per curve of `curves`: its role (same size).
  std::vector<CurveRole> roles;
  std::vector<Region> regions;  ///< painted in order
  /// The shading curves only (role Curve), as meshed; `mesh_index[k]` is the
  /// index in `curves` of meshed curve k.
  offset::Drawing meshed(std::vector<int>* mesh_index = nullptr) const;
  /// "layers[1] 'shadow'"
  std::string label(int index) const;
};

struct ShadingDrawing {
  std::string source = "drawing";
  /// The image domain (page): the particles stop at its edge and it is the
  /// default view. Empty: from the content.
  Box2 domain;
  /// The default view when it differs from the domain (an SVG page whose
  /// shapes reach beyond it); empty: working_domain().
  Box2 page;
  std::vector<Layer> layers;  ///< bottom first; at least one
  /// The extent the §5.4 default gave (3 % of the image diagonal).
  double default_extent = 0;
};

struct ReadOptions {
  /// Fill unset extents and heights with the §5.4 defaults (false: the
  /// drawing format's 0 and 0, as surf2d offset reads them).
  bool chapter5_defaults = true;
};

/// Reads a shading drawing: the plain drawing format (one layer; its
/// `regions` and `background` allowed) or the layered form. Throws IoError /
/// ParseError / InputError naming the file and the JSON path.
ShadingDrawing read_drawing(const std::filesystem::path& path, const ReadOptions& options = {});
ShadingDrawing parse_drawing(const std::string& text, const std::string& source = "drawing",
                             const ReadOptions& options = {});
/// The explicit layered form; parse_drawing() of it gives the same drawing.
std::string to_json(const ShadingDrawing& drawing);
/// Writes to_json() atomically (the previous file survives any failure).
void write_drawing(const ShadingDrawing& drawing, const std::filesystem::path& path);

/// Checks every layer (offset::validate_drawing of its shading curves; basic
/// checks of its outlines) and every region: curve
/// references in range, loops closed (each piece's end at the next one's
/// start), a closed curve alone in its loop, no curve twice in one region,
/// opacities in [0, 1], and an enclosed area. Throws InputError naming the
/// element and what to do.
void validate(const ShadingDrawing& drawing);

/// The domain used for rendering: drawing.domain, else the bounding box of
/// every layer's control points grown by the largest finite extent (at least
/// 5 % of its diagonal on each side).
Box2 working_domain(const ShadingDrawing& drawing);
/// The default view: drawing.page if set, else working_domain().
Box2 default_view_box(const ShadingDrawing& drawing);

}  // namespace surf2d::shading
