// Wavefront OBJ with the de-facto vertex-colour extension `v x y [z] [r g b]`.
#include <cstdio>

#include "halfedge/detail/io_formats.h"
#include "halfedge/detail/text_scan.h"

namespace surf2d::detail {

Mesh parse_obj(std::string_view text, const std::string& file, Warnings* warnings) {
  Mesh mesh;
  std::vector<double> z;
  std::vector<long> vertex_lines;
  std::vector<std::array<double, 3>> rgb;
  long first_plain = 0, first_coloured = 0;  // lines of the first v without / with colour
  std::vector<long long> raw;                 // face indices, positive ones resolved at the end
  std::vector<long> face_lines;
  bool has_z = false;

  LineReader lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const long ln = lines.line_number();
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const auto tok = split_tokens(line);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "v") {
      const size_t n = tok.size() - 1;
      if (n != 2 && n != 3 && n != 6)
        throw ParseError(file, ln, "'v' needs x y, x y z or x y z r g b (found " + std::to_string(n) + " values)");
      if (mesh.positions.size() >= static_cast<size_t>(kMaxElements)) throw ParseError(file, ln, too_many_vertices());
      double val[6];
      for (size_t k = 0; k < n; ++k) {
        const auto d = parse_double(tok[k + 1]);
        if (!d) throw ParseError(file, ln, "malformed number " + quoted(tok[k + 1]) + " (expected a finite decimal)");
        val[k] = *d;
      }
      if (n == 2 && has_z && !mesh.positions.empty())
        throw ParseError(file, ln, "vertex without z after vertices with z; use the same form on every 'v' line");
      if (n >= 3 && !has_z && !mesh.positions.empty())
        throw ParseError(file, ln, "vertex with z after vertices without z; use the same form on every 'v' line");
      has_z = n >= 3;
      mesh.positions.push_back({val[0], val[1]});
      if (has_z) z.push_back(val[2]);
      vertex_lines.push_back(ln);
      if (n == 6) {
        rgb.push_back({val[3], val[4], val[5]});
        if (!first_coloured) first_coloured = ln;
      } else {
        rgb.push_back({0, 0, 0});
        if (!first_plain) first_plain = ln;
      }
    } else if (kw == "f") {
      if (tok.size() - 1 > static_cast<size_t>(kMaxFaceSize))
        throw ParseError(file, ln, face_too_large(mesh.num_faces(), static_cast<long long>(tok.size() - 1)));
      if (raw.size() + tok.size() > static_cast<size_t>(kMaxElements)) throw ParseError(file, ln, too_many_corners());
      const long long nv_now = static_cast<long long>(mesh.positions.size());
      for (size_t k = 1; k < tok.size(); ++k) {
        const std::string_view t = tok[k];
        const std::string_view index_part = t.substr(0, t.find('/'));
        const auto idx = parse_integer(index_part);
        if (!idx) throw ParseError(file, ln, "malformed face index " + quoted(t) + " (expected i, i/t, i/t/n or i//n)");
        if (*idx == 0) throw ParseError(file, ln, "face index 0 is invalid (OBJ indices start at 1; negative ones count back)");
        long long resolved = *idx > 0 ? *idx - 1 : nv_now + *idx;
        if (*idx < 0 && resolved < 0)
          throw ParseError(file, ln, "relative face index " + std::to_string(*idx) + " points before the first vertex (only " +
                                         std::to_string(nv_now) + " vertices so far)");
        raw.push_back(resolved);
      }
      face_lines.push_back(ln);
      mesh.face_offsets.push_back(static_cast<int>(raw.size()));
    } else if (kw == "o" || kw == "g" || kw == "s" || kw == "usemtl" || kw == "mtllib" || kw == "vt" ||
               kw == "vn" || kw == "vp" || kw == "l" || kw == "p") {
      continue;
    } else {
      throw ParseError(file, ln, "unsupported OBJ statement " + quoted(kw) +
                                     " (surf2d reads v, f and ignores o g s usemtl mtllib vt vn vp l p)");
    }
  }

  const long long nv = static_cast<long long>(mesh.positions.size());
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k)
      if (raw[k] >= nv)
        throw ParseError(file, face_lines[f], "face index " + std::to_string(raw[k] + 1) + " out of range (the file has " +
                                                  std::to_string(nv) + " vertices)");
  mesh.face_vertices.assign(raw.begin(), raw.end());

  if (nv > 0 && !first_coloured)
    throw ParseError(file, vertex_lines.front(), "no vertex colours: write 'v x y z r g b' (a gradient mesh needs a colour per vertex)");
  if (first_coloured && first_plain)
    throw ParseError(file, first_plain, "vertex without a colour (other vertices have one, e.g. line " +
                                            std::to_string(first_coloured) + ")");
  bool bytes = false;
  for (const auto& c : rgb)
    for (double v : c) bytes = bytes || v > 1;
  mesh.colors.resize(rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i)
    for (int k = 0; k < 3; ++k) mesh.colors[i][k] = static_cast<float>(bytes ? rgb[i][k] / 255.0 : rgb[i][k]);
  if (has_z) check_planar(file, z, vertex_lines, warnings, &mesh.positions, /*first_index=*/1);
  return mesh;
}

void write_obj(const Mesh& mesh, std::ostream& out) {
  out << "# surf2d gradient mesh: v x y z r g b (sRGB in 0..1), f with 1-based indices\n";
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Color3& c = mesh.colors[v];
    out << "v " << format_double(mesh.positions[v].x) << ' ' << format_double(mesh.positions[v].y) << " 0 "
        << format_float(c[0]) << ' ' << format_float(c[1]) << ' ' << format_float(c[2]) << '\n';
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out << 'f';
    for (int v : mesh.face(f)) out << ' ' << v + 1;
    out << '\n';
  }
}

}  // namespace surf2d::detail
