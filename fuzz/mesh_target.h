#pragma once
// The body shared by the mesh-reader harnesses (fuzz_obj, fuzz_ply, fuzz_off,
// fuzz_mesh_json): parse, validate, and for a valid mesh check the promised
// exact round trip through every writer (docs/format.md: positions and colours
// bit-identical; weights, sharpness and colour space in the native JSON).
#include <cstring>

#include "fuzz/harness.h"
#include "halfedge/io.h"
#include "halfedge/validate.h"

namespace surf2d::fuzz {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline void expect_same_mesh(const Mesh& a, const Mesh& b, bool with_attributes, const char* format) {
  const std::string f = std::string(" (round trip through ") + format + ")";
  expect(a.num_vertices() == b.num_vertices(), "vertex count changed" + f);
  for (int v = 0; v < a.num_vertices(); ++v) {
    expect(same_bits(a.positions[v].x, b.positions[v].x) && same_bits(a.positions[v].y, b.positions[v].y),
           "vertex " + std::to_string(v) + " moved" + f);
    expect(a.colors[v] == b.colors[v], "vertex " + std::to_string(v) + " changed colour" + f);
  }
  expect(a.face_offsets == b.face_offsets && a.face_vertices == b.face_vertices, "faces changed" + f);
  if (!with_attributes) return;
  expect(a.weights == b.weights, "weights changed" + f);
  expect(a.sharpness == b.sharpness, "sharpness changed" + f);
  expect(a.corners == b.corners, "corner sharpness changed" + f);
  expect(a.space == b.space, "colour space changed" + f);
  expect(a.corner_colors.interpolation == b.corner_colors.interpolation &&
             a.corner_colors.colors == b.corner_colors.colors && a.corner_colors.corners == b.corner_colors.corners,
         "corner colours changed" + f);
}

/// Parses `data` as `format`; a valid mesh must survive every writer.
inline void mesh_reader_target(std::string_view data, FileFormat format) {
  Mesh mesh;
  Warnings warnings;
  if (!expect_input_errors([&] { mesh = parse_mesh_string(data, format, kInputName, &warnings); })) return;
  if (!expect_input_errors([&] { validate(mesh, kInputName, &warnings); })) return;
  for (const std::string& w : warnings) check_message(w, "");
  static const std::pair<FileFormat, const char*> formats[] = {
      {FileFormat::Json, "json"}, {FileFormat::Obj, "obj"}, {FileFormat::Ply, "ply"}, {FileFormat::Off, "off"}};
  for (const auto& [out_format, name] : formats)
    for (bool binary : {false, true}) {
      if (binary && out_format != FileFormat::Ply) continue;
      WriteOptions options;
      options.ply_binary = binary;
      const std::string text = format_mesh(mesh, out_format, options);
      Mesh back;
      try {
        back = parse_mesh_string(text, out_format, "round-trip");
        validate(back, "round-trip");
      } catch (const std::exception& e) {
        finding(std::string("a valid mesh written as ") + name + (binary ? " (binary)" : "") +
                " does not read back: " + e.what());
      }
      expect_same_mesh(mesh, back, out_format == FileFormat::Json, name);
    }
}

}  // namespace surf2d::fuzz
