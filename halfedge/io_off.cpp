// Geomview OFF / COFF with per-vertex colours.
#include <cmath>
#include <algorithm>

#include "halfedge/detail/io_formats.h"
#include "halfedge/detail/text_scan.h"

namespace surf2d::detail {
namespace {

// Next line with content (comments removed), split into tokens.
bool next_tokens(LineReader& lines, std::vector<std::string_view>& tok) {
  std::string_view line;
  while (lines.next(line)) {
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    tok = split_tokens(line);
    if (!tok.empty()) return true;
  }
  return false;
}

long long count_value(const std::string& file, long ln, std::string_view tok, const char* what) {
  const auto v = parse_integer(tok);
  if (!v || *v < 0) throw ParseError(file, ln, std::string("malformed ") + what + " count " + quoted(tok));
  if (*v > kMaxElements)
    throw ParseError(file, ln, std::string(what) + " count " + std::to_string(*v) + " exceeds surf2d's limit of " +
                                   std::to_string(kMaxElements) + " (2^30); split the mesh");
  return *v;
}

}  // namespace

Mesh parse_off(std::string_view text, const std::string& file, Warnings* warnings) {
  LineReader lines(text);
  std::vector<std::string_view> tok;
  if (!next_tokens(lines, tok)) throw ParseError(file, 0, "the file is empty");
  long ln = lines.line_number();
  const std::string_view magic = tok[0];
  if (magic != "OFF" && magic != "COFF") {
    if (magic.size() >= 3 && magic.substr(magic.size() - 3) == "OFF")
      throw ParseError(file, ln, "unsupported OFF variant " + quoted(magic) + " (surf2d reads OFF and COFF)");
    throw ParseError(file, ln, "not an OFF file: expected 'OFF' or 'COFF', found " + quoted(magic));
  }
  const bool coff = magic == "COFF";
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  if (counts.empty()) {
    if (!next_tokens(lines, counts)) throw ParseError(file, ln, "missing the vertex and face counts");
    ln = lines.line_number();
  }
  if (counts.size() < 2 || counts.size() > 3)
    throw ParseError(file, ln, "expected 'vertex_count face_count [edge_count]'");
  const long long nv = count_value(file, ln, counts[0], "vertex");
  const long long nf = count_value(file, ln, counts[1], "face");
  if (counts.size() == 3) count_value(file, ln, counts[2], "edge");

  Mesh mesh;
  mesh.positions.reserve(std::min<long long>(nv, 1 << 20));
  mesh.colors.reserve(std::min<long long>(nv, 1 << 20));
  std::vector<double> z;
  std::vector<long> vertex_lines;
  long first_plain = 0, first_coloured = 0;
  // Colour lines of integers 0 and 1 only ("1 0 0") are ambiguous: 0..255
  // by OFF's rule (nearly black), or 0..1 written without decimals.
  bool any_unit = false, any_byte = false;
  std::vector<size_t> unit_ints;
  std::vector<long> unit_int_lines;
  for (long long i = 0; i < nv; ++i) {
    if (!next_tokens(lines, tok))
      throw ParseError(file, lines.line_number(), "the file ends after " + std::to_string(i) + " of " +
                                                      std::to_string(nv) + " vertices (vertex " + std::to_string(i) +
                                                      " is missing)");
    ln = lines.line_number();
    const size_t ncol = tok.size() - 3;
    if (tok.size() < 3 || (ncol != 0 && ncol != 3 && ncol != 4))
      throw ParseError(file, ln, "vertex " + std::to_string(i) + ": expected 'x y z' followed by nothing, 'r g b' or 'r g b a' (found " +
                                     std::to_string(tok.size()) + " values)");
    double v[7];
    for (size_t k = 0; k < tok.size(); ++k) {
      const auto d = parse_double(tok[k]);
      if (!d) throw ParseError(file, ln, "malformed number " + quoted(tok[k]) + " (vertex " + std::to_string(i) + ")");
      v[k] = *d;
    }
    Color3 c{};
    if (ncol == 0) {
      if (coff) throw ParseError(file, ln, "vertex " + std::to_string(i) + " has no colour, but the header says COFF");
      if (!first_plain) first_plain = ln;
    } else {
      // Integers are 0..255, anything with a decimal point or exponent is 0..1
      // (an integer line of 0s and 1s among 0..1 lines: see below).
      bool ints = true;
      for (size_t k = 3; k < 6; ++k) ints = ints && is_integer_token(tok[k]);
      for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(ints ? v[3 + k] / 255.0 : v[3 + k]);
      if (!first_coloured) first_coloured = ln;
      if (!ints) any_unit = true;
      if (ints && v[3] <= 1 && v[4] <= 1 && v[5] <= 1) {
        unit_ints.push_back(static_cast<size_t>(i));
        unit_int_lines.push_back(ln);
      } else if (ints) {
        any_byte = true;
      }
    }
    mesh.add_vertex({v[0], v[1]}, c);
    z.push_back(v[2]);
    vertex_lines.push_back(ln);
  }
  if (nv > 0 && !first_coloured)
    throw ParseError(file, vertex_lines.front(), "no vertex colours: use COFF with 'x y z r g b' lines (a gradient mesh needs a colour per vertex)");
  if (first_coloured && first_plain)
    throw ParseError(file, first_plain, "vertex without a colour (other vertices have one, e.g. line " +
                                            std::to_string(first_coloured) + ")");
  if (!unit_ints.empty()) {
    const std::string where = file + ":" + std::to_string(unit_int_lines.front()) + ": ";
    const std::string count = unit_ints.size() == 1 ? "a colour" : std::to_string(unit_ints.size()) + " colours";
    if (any_unit && !any_byte) {
      // The file's other colours are 0..1: these are too.
      for (size_t i : unit_ints)
        for (int k = 0; k < 3; ++k) mesh.colors[i][k] = std::round(mesh.colors[i][k] * 255.0f);
      if (warnings)
        warnings->push_back(where + count + " of integers 0 and 1 (e.g. '1 0 0') read as 0..1 like the file's other "
                                    "colours; write 1.0 to be explicit");
    } else if (!any_unit && !any_byte && warnings) {
      warnings->push_back(where + "every colour is integers 0 and 1: read as 0..255 by OFF's rule for integers "
                                  "(nearly black); if they mean 0..1, write them with a decimal point (1.0 0.0 0.0)");
    }
  }

  for (long long f = 0; f < nf; ++f) {
    if (!next_tokens(lines, tok))
      throw ParseError(file, lines.line_number(), "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                                                      " faces (face " + std::to_string(f) + " is missing)");
    ln = lines.line_number();
    const auto n = parse_integer(tok[0]);
    if (!n || *n < 0) throw ParseError(file, ln, "face " + std::to_string(f) + ": malformed vertex count " + quoted(tok[0]));
    if (*n > kMaxFaceSize) throw ParseError(file, ln, face_too_large(f, *n));
    if (static_cast<long long>(tok.size()) - 1 < *n)
      throw ParseError(file, ln, "face " + std::to_string(f) + " claims " + std::to_string(*n) + " vertices but lists " +
                                     std::to_string(tok.size() - 1));
    if (mesh.face_vertices.size() + *n > static_cast<size_t>(kMaxElements)) throw ParseError(file, ln, too_many_corners());
    for (long long k = 1; k <= *n; ++k) {
      const auto idx = parse_integer(tok[k]);
      if (!idx) throw ParseError(file, ln, "face " + std::to_string(f) + ": malformed vertex index " + quoted(tok[k]));
      if (*idx < 0 || *idx >= nv)
        throw ParseError(file, ln, "face " + std::to_string(f) + ": vertex index " + std::to_string(*idx) +
                                       " out of range (the file has " + std::to_string(nv) + " vertices, valid 0.." +
                                       std::to_string(nv - 1) + ")");
      mesh.face_vertices.push_back(static_cast<int>(*idx));
    }
    // Tokens after the indices are a face colour: ignored.
    mesh.face_offsets.push_back(static_cast<int>(mesh.face_vertices.size()));
  }
  if (next_tokens(lines, tok))
    throw ParseError(file, lines.line_number(), "unexpected data " + quoted(tok[0]) + " after the last face");
  check_planar(file, z, vertex_lines, warnings, &mesh.positions);
  return mesh;
}

namespace {

// Colours must read back as floats (0..1), so always write a decimal point.
std::string float_text(float v) {
  std::string s = format_float(v);
  if (is_integer_token(s)) s += ".0";
  return s;
}

}  // namespace

void write_off(const Mesh& mesh, std::ostream& out) {
  out << "COFF\n# surf2d gradient mesh: x y z r g b (sRGB floats in 0..1)\n"
      << mesh.num_vertices() << ' ' << mesh.num_faces() << " 0\n";
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Color3& c = mesh.colors[v];
    out << format_double(mesh.positions[v].x) << ' ' << format_double(mesh.positions[v].y) << " 0 "
        << float_text(c[0]) << ' ' << float_text(c[1]) << ' ' << float_text(c[2]) << '\n';
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out << mesh.face_size(f);
    for (int v : mesh.face(f)) out << ' ' << v;
    out << '\n';
  }
}

}  // namespace surf2d::detail
