#pragma once
// The drawing: curves with per-control-point, per-side attributes (extent,
// height, shape), curve kinds, barriers and the domain. The JSON format is
// documented in docs/drawing.md. Readers are strict: every error names the
// file and the JSON path of the offending element (e.g.
// "d.json: curves[2].points[5].left.extent: must be >= 0, got -3").
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/types.h"
#include "offset/curve.h"

namespace surf2d::offset {

/// Attributes of one side of one control point (§4.1.2, §5.3.1, §7.3.3).
struct SideAttributes {
  double extent = 0;  ///< e >= 0 (may be +inf: "as far as possible")
  double height = 0;  ///< h, z of P_{i,1}
  /// 4-row shading profile: P_{i,j} = Q_i + alpha_j (P_{i,1} - Q_i) + beta_j (P_{i,4} - Q_i),
  /// alpha the height fraction, beta the outward fraction, all in [0,1].
  /// Defaults are the bevel of §5.4: P2 at (outward 0.15, height 1), P3 at (0.4, 0).
  double alpha2 = 1.0, beta2 = 0.15, alpha3 = 0.0, beta3 = 0.4;
  /// 3-row Cornsweet profile: NURBS weight of P_{i,2} (§7.3.3), > 0.
  double weight = 0.8;
  /// Colour C of the side at this point (sRGB-encoded), used by the rgb
  /// composition of shading curves (Eq. 5.3): every control-mesh point of
  /// Q_i gets it. Meshing ignores it.
  Color3 color{0, 0, 0};
};

/// How a shading surface is applied to the image (§5.3.2); meshing ignores it.
enum class Composition {
  Luminance,  ///< R_L = I_L + S in CIELAB (Eq. 5.2)
  Rgb,        ///< R = S I_C + (1 - S) I, S in [0, 1] (Eq. 5.3)
};

enum class CurveKind {
  Boundary,  ///< a separate surface on each side
  Slope,     ///< one surface across the curve; P_{i,1} shared by both sides
};

enum class EndStyle {
  Fade,   ///< open-curve end points get zero extent and height (triangles, §4.2.5)
  Sharp,  ///< end points are treated as any other control point
};

enum class Side { Left = 0, Right = 1 };
inline const char* side_name(Side s) { return s == Side::Left ? "left" : "right"; }

/// A curve of the drawing with its attributes.
struct DrawingCurve {
  std::string name;  ///< optional; used in messages ("curve 3 'eye'")
  Curve curve;
  CurveKind kind = CurveKind::Boundary;
  EndStyle ends = EndStyle::Sharp;
  bool enabled[2] = {true, true};  ///< mesh enabled on the left / right side
  /// attributes[s][i]: side s (0 left, 1 right) of control point i.
  std::vector<SideAttributes> attributes[2];
  /// Composition of each side's surface (shading; meshing ignores it).
  Composition composition[2] = {Composition::Luminance, Composition::Luminance};
  /// "curves[3] 'eye'" — for messages.
  std::string label(int index) const;
};

/// The attributes at a junction of two curve sides whose heights have the
/// same sign (§4.2.5): the mean of every attribute (an infinite extent with
/// a finite one gives the finite one).
SideAttributes junction_mean(const SideAttributes& a, const SideAttributes& b);

/// The profile decides the number of rows m of every control mesh.
enum class Profile {
  Shading,    ///< m = 4 (§5.3.1)
  Cornsweet,  ///< m = 3 (§7.3.3)
};

struct Drawing {
  std::vector<DrawingCurve> curves;
  Profile profile = Profile::Shading;
  /// Image domain; rays and particles stop at its edge. Empty: unbounded
  /// (a margin around the curves is used where a finite domain is needed).
  Box2 domain;
  /// Barrier polylines: rays and particles stop there (termination case iii).
  std::vector<std::vector<Vec2>> barriers;
  /// Barrier raster mask, converted on reading to barrier segments along the
  /// boundary of the set pixels (pixel (c, r) covers [x0+c*s, x0+(c+1)*s] x
  /// [y0+r*s, y0+(r+1)*s]).
  std::vector<std::pair<Vec2, Vec2>> mask_segments;
  /// Where the drawing came from, for messages.
  std::string source = "drawing";
};

/// Reads and validates a drawing file. Throws IoError when it cannot be read
/// and InputError (via ParseError) naming the file and the JSON path.
Drawing read_drawing(const std::filesystem::path& path);
/// Parses a drawing from JSON text; `source` names it in messages.
Drawing parse_drawing(const std::string& text, const std::string& source = "drawing");
/// Writes the full (explicit) form atomically; read_drawing() of it gives the
/// same drawing back.
void write_drawing(const Drawing& drawing, const std::filesystem::path& path);
std::string drawing_to_json(const Drawing& drawing);

/// Checks the drawing independently of how it was made: at least one curve,
/// finite coordinates and attributes, extent >= 0, shape fractions in [0,1],
/// weight > 0, no two curves (or two non-adjacent parts of one curve) crossing
/// or touching except at shared end points / corners (junctions), and no two
/// control polygons crossing. Throws InputError naming the curves and the
/// crossing point. O(s log s) in the number of sampled segments s.
void validate_drawing(const Drawing& drawing);

/// A crossing between two sampled curves.
struct Crossing {
  int curve_a = 0, curve_b = 0;
  Vec2 point;
  bool control_polygon = false;  ///< the crossing is between control polygons
};
/// All crossings (at most `limit`) between the sampled curves and between
/// the control polygons. Junctions (coincident end points / corners) are not
/// crossings.
std::vector<Crossing> find_crossings(const Drawing& drawing, int limit = 16);

}  // namespace surf2d::offset
