#pragma once
// Private helpers shared by the file readers and writers: strict number
// parsing, exact number formatting, line splitting and size limits.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "halfedge/mesh.h"

namespace surf2d::detail {

/// Largest face (number of vertices) any reader accepts.
inline constexpr long long kMaxFaceSize = 1 << 20;
/// Largest vertex / face count any reader accepts (indices are int).
inline constexpr long long kMaxElements = 1LL << 30;

/// Whole file as bytes; IoError naming the path when it cannot be read.
std::string read_file_bytes(const std::filesystem::path& path);

/// Strict decimal floating point: the whole token must be a finite number
/// (optional leading '+'); "nan", "inf", "1.0abc", overflow -> nullopt.
std::optional<double> parse_double(std::string_view token);
/// Strict decimal integer (optional sign); anything else -> nullopt.
std::optional<long long> parse_integer(std::string_view token);
/// True when the token looks like an integer (digits with optional sign).
bool is_integer_token(std::string_view token);

/// Shortest text that reads back (as a double) to exactly `v`.
std::string format_double(double v);
/// Shortest text that reads back (as a double, then cast to float) to exactly `v`.
std::string format_float(float v);

/// Splits on spaces, tabs, \r, \f, \v.
std::vector<std::string_view> split_tokens(std::string_view line);

/// Iterates over the lines of a text (\n, \r\n), 1-based line numbers.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  /// Next line without its terminator; false at the end of the text.
  bool next(std::string_view& line);
  long line_number() const { return line_; }
  /// Bytes not yet consumed.
  std::string_view rest() const { return text_.substr(pos_); }
  size_t position() const { return pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  long line_ = 0;
};

/// True when `text` is empty or only whitespace.
bool is_blank(std::string_view text);

/// A third coordinate per vertex, read from a 3D file: when every z is equal
/// it is dropped (with a warning unless it is 0). Otherwise, with
/// `positions` (x, y per vertex) all in a plane y = c (or x = c), the mesh is
/// read in that plane as (x, z) (or (y, z)) with a warning naming it;
/// otherwise ParseError names the line of the first vertex whose z differs
/// from the first one's (numbered from `first_index`: 1 for OBJ).
void check_planar(const std::string& file, const std::vector<double>& z, const std::vector<long>& lines,
                  Warnings* warnings, std::vector<Vec2>* positions = nullptr, int first_index = 0);

/// The messages of the element limits, naming the limit: "the file has more
/// than 1073741824 (2^30) vertices, surf2d's limit" and the like.
std::string too_many_vertices();
std::string too_many_corners();
std::string face_too_large(long long face, long long size);

/// "name:line: " prefix-free element names, e.g. "vertex 12".
std::string quoted(std::string_view token);

}  // namespace surf2d::detail
