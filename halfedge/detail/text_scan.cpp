#include "halfedge/detail/text_scan.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <ostream>
#include <sstream>

namespace surf2d::detail {

std::string read_file_bytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw IoError("cannot read '" + path.string() + "': it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path.string() + "': " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError("cannot read '" + path.string() + "': " + std::strerror(errno));
  return std::move(s).str();
}

std::optional<double> parse_double(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  if (t.empty()) return std::nullopt;
  // from_chars accepts "inf" and "nan"; require a digit or '.' up front.
  const char c0 = t[0] == '-' && t.size() > 1 ? t[1] : t[0];
  if (!(std::isdigit(static_cast<unsigned char>(c0)) || c0 == '.')) return std::nullopt;
  double v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  if (t.empty()) return std::nullopt;
  long long v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

bool is_integer_token(std::string_view t) {
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.remove_prefix(1);
  if (t.empty()) return false;
  for (char c : t)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

std::string format_double(double v) {
  if (v == 0 && std::signbit(v)) return "-0.0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_float(float v) {
  if (v == 0 && std::signbit(v)) return "-0.0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  // Readers parse as double and cast to float; make sure that gives v back.
  double back = 0;
  std::from_chars(s.data(), s.data() + s.size(), back);
  if (static_cast<float>(back) == v) return s;
  return format_double(static_cast<double>(v));
}

void write_plain_body(const Mesh& mesh, std::ostream& out, std::string (*color_text)(float)) {
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Color3& c = mesh.colors[v];
    out << format_double(mesh.positions[v].x) << ' ' << format_double(mesh.positions[v].y) << " 0 "
        << color_text(c[0]) << ' ' << color_text(c[1]) << ' ' << color_text(c[2]) << '\n';
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out << mesh.face_size(f);
    for (int v : mesh.face(f)) out << ' ' << v;
    out << '\n';
  }
}

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const size_t end = text_.find('\n', pos_);
  const size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(pos_, stop - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++line_;
  return true;
}

bool is_blank(std::string_view text) {
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  return true;
}

void check_planar(const std::string& file, const std::vector<double>& z, const std::vector<long>& lines,
                  Warnings* warnings, std::vector<Vec2>* positions, int first_index) {
  if (z.empty()) return;
  for (size_t i = 0; i < z.size(); ++i)
    if (!std::isfinite(z[i]))
      throw ParseError(file, i < lines.size() ? lines[i] : 0,
                       "vertex " + std::to_string(i + first_index) +
                           " has a z coordinate that is not a finite number; give every vertex a finite z (or "
                           "write x y only)");
  size_t differs = 0;
  for (size_t i = 1; i < z.size() && !differs; ++i)
    if (z[i] != z[0]) differs = i;
  if (!differs) {
    if (z[0] != 0 && warnings)
      warnings->push_back(file + ": every vertex has z = " + format_double(z[0]) + "; the z coordinate was dropped");
    return;
  }
  // Not in a plane z = c: another axis-aligned plane (a y-up tool's ground
  // plane y = c, or x = c) is read with a warning naming it.
  if (positions && positions->size() == z.size()) {
    std::vector<Vec2>& p = *positions;
    bool x_const = true, y_const = true;
    for (size_t i = 1; i < p.size(); ++i) {
      x_const = x_const && p[i].x == p[0].x;
      y_const = y_const && p[i].y == p[0].y;
    }
    if (y_const || x_const) {
      const double c = y_const ? p[0].y : p[0].x;
      for (size_t i = 0; i < p.size(); ++i) p[i] = y_const ? Vec2{p[i].x, z[i]} : Vec2{p[i].y, z[i]};
      if (warnings)
        warnings->push_back(file + ": the mesh lies in the plane " + (y_const ? "y" : "x") + " = " + format_double(c) +
                            " (as y-up tools such as Blender and MeshLab write a ground plane); read as 2D (" +
                            (y_const ? "x, z" : "y, z") + "), seen from +" + (y_const ? "y" : "x") +
                            "; add --y-up if the picture is upside down");
      return;
    }
  }
  throw ParseError(file, differs < lines.size() ? lines[differs] : 0,
                   "vertex " + std::to_string(differs + first_index) + " has z = " + format_double(z[differs]) +
                       " but vertex " + std::to_string(first_index) + " has z = " + format_double(z[0]) +
                       "; surf2d meshes are 2D: give every vertex the same z (or write x y only), or put the mesh "
                       "in a plane x = c or y = c");
}

std::string too_many_vertices() {
  return "the file has more than " + std::to_string(kMaxElements) + " (2^30) vertices, surf2d's limit; split the mesh";
}

std::string too_many_corners() {
  return "the faces have more than " + std::to_string(kMaxElements) +
         " (2^30) vertices in all, surf2d's limit; split the mesh";
}

std::string face_too_large(long long face, long long size) {
  return "face " + std::to_string(face) + " has " + std::to_string(size) + " vertices; surf2d reads faces of at most " +
         std::to_string(kMaxFaceSize) + " (2^20) vertices";
}

std::string quoted(std::string_view token) { return quoted_text(token, 40, QuoteBytes::Ascii); }

}  // namespace surf2d::detail
