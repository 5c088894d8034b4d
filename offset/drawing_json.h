#pragma once
// The JSON side of the drawing format (docs/drawing.md), shared with formats
// that embed drawings (shading/drawing.h: layers of curves with regions):
// strict typed readers that name the file and the JSON path of every error,
// duplicate-key detection, the curve and attribute parsers, and the writers.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "offset/drawing.h"

namespace surf2d::offset::json_io {

using nlohmann::json;

/// Typed reads of JSON values; every failure throws ParseError
/// "SOURCE: $.json.path: message".
class JsonReader {
 public:
  /// `text` (optional) is the parsed text: errors then give the line of the
  /// JSON path (core/json_read.h's line_of_json_path); it must outlive the reader.
  explicit JsonReader(std::string source, std::string_view text = {}) : source_(std::move(source)), text_(text) {}
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const std::string& path, const std::string& message) const;
  /// A number, or "inf" / "infinity" (for extents).
  double number(const json& j, const std::string& path) const;
  /// A finite number.
  double finite(const json& j, const std::string& path) const;
  bool boolean(const json& j, const std::string& path) const;
  std::string string(const json& j, const std::string& path) const;
  /// [x, y]
  Vec2 point(const json& j, const std::string& path) const;
  /// A colour: a CSS colour string ("#ff8800", "#f80", "rgb(255, 136, 0)",
  /// "orange") or [r, g, b] with components in [0, 1]; sRGB-encoded.
  Color3 color(const json& j, const std::string& path) const;
  /// Fails for a key of `obj` not in `keys`, listing the allowed ones.
  void allowed(const json& obj, const std::string& path, std::initializer_list<const char*> keys) const;
  void allowed(const json& obj, const std::string& path, const std::vector<std::string>& keys) const;
  /// Applies the attribute keys present in `obj` (extent, height, alpha2,
  /// beta2, alpha3, beta3, weight, color) to `a`.
  void attributes(const json& obj, const std::string& path, SideAttributes& a) const;

 private:
  std::string source_;
  std::string_view text_;
};

/// A number / point for messages (10 significant digits): "12.5", "(1, 2)".
std::string format_number(double v);
std::string format_point(Vec2 p);

/// The whole file as text. IoError when it cannot be read (or is a
/// directory); ParseError "empty file" when it holds only white space.
std::string read_text_file(const std::filesystem::path& path);

/// The attribute keys (per side, per point): extent, height, alpha2, beta2,
/// alpha3, beta3, weight, color.
const std::vector<std::string>& attribute_keys();

/// Throws InputError "SOURCE: PATH.key: ..." unless `a` is in range.
void check_attributes(const SideAttributes& a, const std::string& path, const std::string& source);

/// Parses JSON text with surf2d::parse_json_text() (core/json_read.h: depth
/// limit, repeated keys, numbers, messages with line and column).
json parse_json(const std::string& text, const std::string& source);

/// "luminance" | "rgb" at `path` (ParseError otherwise).
Composition parse_composition(const JsonReader& r, const json& j, const std::string& path);
const char* to_string(Composition c);

/// One curve (object or list of points) at JSON path `path`, with `base` as
/// the attributes below the curve's own keys and `composition` as the
/// default composition of both sides.
DrawingCurve parse_curve(const JsonReader& r, const json& jc, const std::string& path, const SideAttributes& base,
                         Composition composition = Composition::Luminance);

/// The keys of a curve object.
const std::vector<std::string>& curve_keys();

/// Top-level pieces of a drawing object, each read if present in `j`:
/// "domain", "defaults", "barriers", "barrier_mask" (into `d` and `base`).
void parse_domain(const JsonReader& r, const json& j, const std::string& path, Drawing& d);
void parse_defaults(const JsonReader& r, const json& j, const std::string& path, SideAttributes& base);
void parse_barriers(const JsonReader& r, const json& j, const std::string& path, Drawing& d);

/// The explicit form of one curve / of the barriers (raster masks written as
/// their boundary edges), as drawing_to_json() writes them.
json curve_to_json(const DrawingCurve& c);
json barriers_to_json(const Drawing& d);

}  // namespace surf2d::offset::json_io
