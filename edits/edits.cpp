#include "edits/edits.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/enum_names.h"
#include "core/errors.h"

namespace surf2d {

namespace {

constexpr EnumName<ColorEditMode> kModeNames[] = {
    {ColorEditMode::None, "none"}, {ColorEditMode::Offset, "offset"}, {ColorEditMode::Pin, "pin"}};

}  // namespace

std::string to_string(ColorEditMode m) { return std::string(enum_name(kModeNames, m)); }

const VertexEdit* Edits::find(int level, int vertex) const {
  auto it = vertices.find({level, vertex});
  return it == vertices.end() ? nullptr : &it->second;
}

VertexEdit Edits::get(int level, int vertex) const {
  const VertexEdit* e = find(level, vertex);
  return e ? *e : VertexEdit{};
}

void Edits::set(int level, int vertex, const VertexEdit& edit) {
  if (level < 0 || vertex < 0)
    throw ArgumentError("edit target (level " + std::to_string(level) + ", vertex " + std::to_string(vertex) +
                        ") must have a non-negative level and vertex index");
  if (edit.empty())
    vertices.erase({level, vertex});
  else
    vertices[{level, vertex}] = edit;
}

int Edits::max_level() const { return vertices.empty() ? -1 : vertices.rbegin()->first.first; }

std::string Edits::deepest_text() const {
  if (vertices.empty()) return "no edit";
  const auto& [key, e] = *vertices.rbegin();
  return "the edit of level " + std::to_string(key.first) + " vertex " + std::to_string(key.second);
}

bool has_edge(const Mesh& mesh, int from, int to) {
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto face = mesh.face(f);
    const size_t n = face.size();
    for (size_t i = 0; i < n; ++i) {
      const int a = face[i], b = face[(i + 1) % n];
      if ((a == from && b == to) || (a == to && b == from)) return true;
    }
  }
  return false;
}

double max_weight(const Mesh& mesh, int from, int to) { return std::min(2.0, 2.0 - mesh.weight(to, from)); }

double clamp_weight(const Mesh& mesh, int from, int to, double d) {
  if (!std::isfinite(d)) d = kDefaultWeight;
  return std::clamp(d, 0.0, std::max(0.0, max_weight(mesh, from, to)));
}

void set_weight_checked(Mesh& mesh, int from, int to, double d) {
  const std::string edge = "(" + std::to_string(from) + ", " + std::to_string(to) + ")";
  if (from < 0 || to < 0 || from >= mesh.num_vertices() || to >= mesh.num_vertices() || !has_edge(mesh, from, to))
    throw ArgumentError("weight " + edge + ": not an edge of the control mesh (it has " +
                        std::to_string(mesh.num_vertices()) + " vertices)");
  if (!std::isfinite(d) || d < 0 || d > 2)
    throw ArgumentError("weight " + edge + ": d = " + std::to_string(d) + " is outside [0, 2]");
  const double limit = max_weight(mesh, from, to);
  if (d > limit)
    throw ArgumentError("weight " + edge + ": d = " + std::to_string(d) + " with d" + "(" + std::to_string(to) +
                        ", " + std::to_string(from) + ") = " + std::to_string(mesh.weight(to, from)) +
                        " exceeds d_ab + d_ba <= 2 (the surface would fold, §6.3.3); use at most " +
                        std::to_string(limit));
  mesh.set_weight(from, to, d);
}

void set_corner_checked(Mesh& mesh, int v, double s) {
  if (v < 0 || v >= mesh.num_vertices())
    throw ArgumentError("corner of vertex " + std::to_string(v) + ": the control mesh has " +
                        std::to_string(mesh.num_vertices()) + " vertices (0.." +
                        std::to_string(mesh.num_vertices() - 1) + ")");
  if (!(s >= 0))
    throw ArgumentError("corner of vertex " + std::to_string(v) + ": sharpness " + std::to_string(s) +
                        " is not >= 0 (0 none, a number semi-sharp, inf a sharp corner)");
  mesh.set_vertex_sharpness(v, s);
}

}  // namespace surf2d
