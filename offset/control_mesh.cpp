#include "offset/control_mesh.h"

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/format.h"

namespace surf2d::offset {

RowPoint row_point(const Column& c, int j, int m) {
  if (j == 0) return {c.base, c.height, 1.0};
  if (j == m - 1) return {c.outer, 0.0, 1.0};
  if (m == 3) return {c.base, 0.0, c.a.weight};
  const double alpha = j == 1 ? c.a.alpha2 : c.a.alpha3;
  const double beta = j == 1 ? c.a.beta2 : c.a.beta3;
  return {c.base + beta * (c.outer - c.base), alpha * c.height, 1.0};
}

namespace {

using Key = std::tuple<double, double, double, double>;

struct Builder {
  ControlMesh& cm;
  std::map<Key, int> index;

  int vertex(const RowPoint& p, int column, int row) {
    const Key k{p.xy.x, p.xy.y, p.z, p.weight};
    auto it = index.find(k);
    if (it != index.end()) return it->second;
    const int v = cm.mesh.add_vertex(p.xy, Color3{0.5f, 0.5f, 0.5f});
    cm.heights.push_back(p.z);
    cm.weights.push_back(p.weight);
    cm.vertex_column.push_back(column);
    cm.vertex_row.push_back(row);
    index.emplace(k, v);
    return v;
  }

  void face(const std::array<int, 4>& f, int column) {
    // drop consecutive duplicates (cyclically); (a fixed buffer: no allocation per face)
    std::array<int, 4> g;
    size_t n = 0;
    for (int v : f)
      if (n == 0 || g[n - 1] != v) g[n++] = v;
    while (n > 1 && g[0] == g[n - 1]) --n;
    if (n < 3) return;
    for (size_t i = 0; i < n; ++i)
      for (size_t k = i + 1; k < n; ++k)
        if (g[i] == g[k]) return;  // pinched: not a face
    cm.mesh.add_face(std::span<const int>(g.data(), n));
    cm.face_column.push_back(column);
  }

  void strip(const std::vector<Column>& columns, bool closed, bool left) {
    const int m = cm.rows;
    const int n = static_cast<int>(columns.size());
    std::vector<int> ids(static_cast<size_t>(n) * m);  // column i, row j at i * m + j
    const int first = static_cast<int>(cm.column_list.size());
    cm.column_list.insert(cm.column_list.end(), columns.begin(), columns.end());
    cm.strips.push_back({first, n, closed, left});
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) ids[static_cast<size_t>(i) * m + j] = vertex(row_point(columns[i], j, m), first + i, j);
    const int count = closed ? n : n - 1;
    for (int i = 0; i < count; ++i) {
      const int* a = ids.data() + static_cast<size_t>(i) * m;
      const int* b = ids.data() + static_cast<size_t>((i + 1) % n) * m;
      for (int j = 0; j + 1 < m; ++j) {
        if (left) face({a[j], b[j], b[j + 1], a[j + 1]}, cm.columns + i);
        else face({a[j], a[j + 1], b[j + 1], b[j]}, cm.columns + i);
      }
    }
    cm.columns += n;
  }
};

}  // namespace

ControlMesh assemble(const std::vector<Column>& columns, bool closed, bool left, int m) {
  if (m != 3 && m != 4) throw ArgumentError("offset::assemble: rows must be 3 or 4, got " + std::to_string(m));
  ControlMesh cm;
  cm.rows = m;
  cm.mesh.space = ColorSpace::Lab;
  Builder b{cm, {}};
  b.strip(columns, closed, left);
  return cm;
}

void append_strip(ControlMesh& cm, const std::vector<Column>& columns, bool closed, bool left) {
  Builder b{cm, {}};
  for (int v = 0; v < cm.mesh.num_vertices(); ++v)
    b.index.emplace(Key{cm.mesh.positions[v].x, cm.mesh.positions[v].y, cm.heights[v], cm.weights[v]}, v);
  b.strip(columns, closed, left);
}

ControlMesh reassemble(const ControlMesh& cm, const std::vector<Column>& columns) {
  if (columns.size() != cm.column_list.size())
    throw ArgumentError("offset::reassemble: " + std::to_string(columns.size()) + " columns for a mesh of " +
                        std::to_string(cm.column_list.size()));
  ControlMesh out;
  out.rows = cm.rows;
  out.mesh.space = cm.mesh.space;
  out.name = cm.name;
  out.curve = cm.curve;
  out.side = cm.side;
  Builder b{out, {}};
  for (const auto& s : cm.strips) {
    const std::vector<Column> part(columns.begin() + s.first, columns.begin() + s.first + s.count);
    b.strip(part, s.closed, s.left);
  }
  return out;
}

namespace {

std::string num(double v) { return format_number(v, 17); }

}  // namespace

std::string control_meshes_to_obj(const std::vector<ControlMesh>& meshes) {
  std::ostringstream os;
  os << "# surf2d control meshes: v x y z (z = height); one o group per mesh\n";
  int base = 1;
  for (const ControlMesh& cm : meshes) {
    os << "o " << cm.name << "\n";
    for (int v = 0; v < cm.mesh.num_vertices(); ++v)
      os << "v " << num(cm.mesh.positions[v].x) << ' ' << num(cm.mesh.positions[v].y) << ' ' << num(cm.heights[v])
         << "\n";
    for (int f = 0; f < cm.mesh.num_faces(); ++f) {
      os << "f";
      for (int v : cm.mesh.face(f)) os << ' ' << v + base;
      os << "\n";
    }
    base += cm.mesh.num_vertices();
  }
  return os.str();
}

std::string control_meshes_to_json(const std::vector<ControlMesh>& meshes) {
  nlohmann::json j;
  j["format"] = "surf2d-control-meshes";
  j["version"] = 1;
  nlohmann::json arr = nlohmann::json::array();
  for (const ControlMesh& cm : meshes) {
    nlohmann::json o;
    o["name"] = cm.name;
    o["curve"] = cm.curve;
    o["side"] = cm.side == 0 ? "left" : cm.side == 1 ? "right" : "both";
    o["rows"] = cm.rows;
    nlohmann::json vs = nlohmann::json::array();
    for (int v = 0; v < cm.mesh.num_vertices(); ++v) {
      nlohmann::json jv = {cm.mesh.positions[v].x, cm.mesh.positions[v].y, cm.heights[v]};
      vs.push_back(jv);
    }
    o["vertices"] = vs;
    nlohmann::json ws = nlohmann::json::array();
    for (double w : cm.weights) ws.push_back(w);
    o["weights"] = ws;
    nlohmann::json fs = nlohmann::json::array();
    for (int f = 0; f < cm.mesh.num_faces(); ++f) {
      nlohmann::json jf = nlohmann::json::array();
      for (int v : cm.mesh.face(f)) jf.push_back(v);
      fs.push_back(jf);
    }
    o["faces"] = fs;
    arr.push_back(o);
  }
  j["meshes"] = arr;
  return j.dump(1) + "\n";
}

namespace {

std::string to_ply(const std::vector<ControlMesh>& meshes) {
  int nv = 0, nf = 0;
  for (const ControlMesh& cm : meshes) { nv += cm.mesh.num_vertices(); nf += cm.mesh.num_faces(); }
  std::ostringstream os;
  os << "ply\nformat ascii 1.0\ncomment surf2d control meshes (z = height)\n";
  os << "element vertex " << nv << "\nproperty double x\nproperty double y\nproperty double z\nproperty double weight\n";
  os << "element face " << nf << "\nproperty list uchar int vertex_indices\nproperty int mesh\nend_header\n";
  for (const ControlMesh& cm : meshes)
    for (int v = 0; v < cm.mesh.num_vertices(); ++v)
      os << num(cm.mesh.positions[v].x) << ' ' << num(cm.mesh.positions[v].y) << ' ' << num(cm.heights[v]) << ' '
         << num(cm.weights[v]) << "\n";
  int base = 0;
  for (size_t k = 0; k < meshes.size(); ++k) {
    const ControlMesh& cm = meshes[k];
    for (int f = 0; f < cm.mesh.num_faces(); ++f) {
      os << cm.mesh.face_size(f);
      for (int v : cm.mesh.face(f)) os << ' ' << v + base;
      os << ' ' << k << "\n";
    }
    base += cm.mesh.num_vertices();
  }
  return os.str();
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void write_control_meshes(const std::vector<ControlMesh>& meshes, const std::filesystem::path& path) {
  const std::string p = path.string();
  std::string text;
  if (ends_with(p, ".obj")) text = control_meshes_to_obj(meshes);
  else if (ends_with(p, ".ply")) text = to_ply(meshes);
  else if (ends_with(p, ".json")) text = control_meshes_to_json(meshes);
  else throw ArgumentError(p + ": unknown output format; use *.obj, *.ply or *.gmesh.json");
  write_bytes_atomic(path, text);
}

}  // namespace surf2d::offset
