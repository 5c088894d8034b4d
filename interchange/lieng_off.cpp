#include "interchange/lieng_off.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/color.h"
#include "core/file_kind.h"
#include "halfedge/detail/text_scan.h"
#include "interchange/detail/numbers.h"
#include "halfedge/validate.h"
#include "subdivide/refiner.h"

namespace surf2d {
namespace {

struct Line {
  long number = 0;
  std::vector<std::string_view> tokens;
};

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> out;
  long n = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    ++n;
    std::string_view line = text.substr(pos, end - pos);
    Line l;
    l.number = n;
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      const size_t j = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
      if (i > j) l.tokens.push_back(line.substr(j, i - j));
    }
    if (!l.tokens.empty()) out.push_back(std::move(l));
    if (end == text.size()) break;
    pos = end + 1;
  }
  return out;
}

using detail::to_double;
using detail::to_int;

struct RawVertex {
  long line = 0;
  double x = 0, y = 0, z = 0, c[3] = {0, 0, 0};
  std::vector<int> nb;
  std::vector<Vec2> vec;       // version 3
  std::vector<double> weight;  // versions 1, 2
  std::vector<long long> sharp;
  bool snapped = false;
};

}  // namespace

bool is_lieng_off(std::string_view text) { return is_lieng_off_text(text); }

MeshWithEdits parse_lieng_off(std::string_view text, const std::string& name, Warnings* warnings) {
  auto fail = [&](long line, const std::string& msg) { return ParseError(name, line, msg); };
  const std::vector<Line> lines = split_lines(text);
  if (lines.empty()) throw fail(0, "empty file; expected the OFF header of the Lieng et al. 2017 tool");
  if (!is_lieng_off(text))
    throw fail(lines[0].number, "not the OFF dialect of the Lieng et al. 2017 tool (OFF, then \"nv nf mode\", then "
                                "vertex lines \"x y z c1 c2 c3 k n_1..n_k ...\")");
  long long nv = 0, nf = 0, mode = 0;
  const Line& counts = lines[1];
  if (!to_int(counts.tokens[0], nv) || !to_int(counts.tokens[1], nf) || nv < 1 || nf < 1 || nv > (1 << 30) ||
      nf > (1 << 30))
    throw fail(counts.number, "expected \"vertex_count face_count colour_mode\" with positive counts");
  to_int(counts.tokens[2], mode);
  if (static_cast<long long>(lines.size()) < 2 + nv + nf)
    throw fail(lines.back().number, "the file has " + std::to_string(lines.size() - 2) + " data lines but the header "
                                    "announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                    " faces");
  if (static_cast<long long>(lines.size()) > 2 + nv + nf)
    throw fail(lines[2 + nv + nf].number, "data after the last face (the header announces " + std::to_string(nf) +
                                              " faces)");
  int version = 0;
  long version_line = 0;
  std::vector<RawVertex> raw(nv);
  for (long long i = 0; i < nv; ++i) {
    const Line& l = lines[2 + i];
    const auto& t = l.tokens;
    RawVertex& v = raw[i];
    v.line = l.number;
    if (t.size() < 7) throw fail(l.number, "vertex " + std::to_string(i) + ": expected x y z c1 c2 c3 valence ...");
    double nums[6];
    for (int k = 0; k < 6; ++k)
      if (!to_double(t[k], nums[k]))
        throw fail(l.number, "vertex " + std::to_string(i) + ": " + detail::quoted(t[k]) + " is not a finite number");
    v.x = nums[0];
    v.y = nums[1];
    v.z = nums[2];
    for (int k = 0; k < 3; ++k) v.c[k] = nums[3 + k];
    long long k = 0;
    if (!to_int(t[6], k) || k < 0 || static_cast<size_t>(7 + k) > t.size())
      throw fail(l.number, "vertex " + std::to_string(i) + ": valence " + detail::quoted(t[6]) +
                               " is not a count of the neighbour ids that follow");
    for (long long j = 0; j < k; ++j) {
      long long id = 0;
      if (!to_int(t[7 + j], id) || id < 0 || id >= nv)
        throw fail(l.number, "vertex " + std::to_string(i) + ": neighbour " + detail::quoted(t[7 + j]) +
                                 " is not a vertex index in [0, " + std::to_string(nv - 1) + "]");
      v.nb.push_back(static_cast<int>(id));
    }
    const size_t rest = t.size() - 7 - k;
    const int ver = k == 0 ? 0 : lieng_off_vertex_version(rest, k);
    if (k > 0 && ver == 0)
      throw fail(l.number, "vertex " + std::to_string(i) + ": " + std::to_string(rest) + " numbers after the " +
                               std::to_string(k) + " neighbour ids fit no version of the format (3: " +
                               std::to_string(3 * k + 1) + " or " + std::to_string(3 * k + 3) + ", 2: " +
                               std::to_string(2 * k + 1) + ", 1: " + std::to_string(k) + ")");
    if (ver != 0) {
      if (version == 0) {
        version = ver;
        version_line = l.number;
      } else if (ver != version) {
        throw fail(l.number, "vertex " + std::to_string(i) + " is written in version " + std::to_string(ver) +
                                 " of the format, but line " + std::to_string(version_line) + " in version " +
                                 std::to_string(version));
      }
    }
    size_t at = 7 + k;
    auto num = [&](const char* what) {
      double d = 0;
      if (!to_double(t[at], d))
        throw fail(l.number, "vertex " + std::to_string(i) + ": " + what + " " + detail::quoted(t[at]) +
                                 " is not a finite number");
      ++at;
      return d;
    };
    if (ver == 3) {
      for (long long j = 0; j < k; ++j) {
        const double gx = num("constraint vector");
        const double gy = num("constraint vector");
        v.vec.push_back({gx, gy});
      }
      for (long long j = 0; j < k; ++j) {
        long long sv = 0;
        if (!to_int(t[at], sv)) throw fail(l.number, "vertex " + std::to_string(i) + ": sharpness " +
                                                         detail::quoted(t[at]) + " is not an integer");
        v.sharp.push_back(sv);
        ++at;
      }
      long long flag = 0;
      if (!to_int(t[at], flag) || (flag != 0 && flag != 1))
        throw fail(l.number, "vertex " + std::to_string(i) + ": the flag after the sharpness values must be 0 or 1");
      ++at;
      v.snapped = flag == 1;
      if (v.snapped != (rest == 3 * static_cast<size_t>(k) + 3))
        throw fail(l.number, "vertex " + std::to_string(i) + ": flag " + std::to_string(flag) + " but " +
                                 std::to_string(t.size() - at) + " numbers follow it");
    } else if (ver == 2 || ver == 1) {
      for (long long j = 0; j < k; ++j) v.weight.push_back(num("weight"));
    }
  }
  // Faces.
  Mesh m;
  m.space = mode == 0 ? ColorSpace::Lab : ColorSpace::SRGB;
  std::vector<std::vector<int>> faces;
  for (long long f = 0; f < nf; ++f) {
    const Line& l = lines[2 + nv + f];
    const auto& t = l.tokens;
    long long n = 0;
    if (!to_int(t[0], n) || n < 3 || static_cast<size_t>(n) + 1 != t.size())
      throw fail(l.number, "face " + std::to_string(f) + ": expected \"n i_1 .. i_n\" with n >= 3 and n indices");
    std::vector<int> fv;
    for (long long j = 0; j < n; ++j) {
      long long id = 0;
      if (!to_int(t[1 + j], id) || id < 0 || id >= nv)
        throw fail(l.number, "face " + std::to_string(f) + ": index " + detail::quoted(t[1 + j]) +
                                 " is not a vertex index in [0, " + std::to_string(nv - 1) + "]");
      fv.push_back(static_cast<int>(id));
    }
    faces.push_back(std::move(fv));
  }
  // Only vertices used by faces (the tool's neighbour ids refer to them).
  std::vector<int> remap(nv, -1);
  for (const auto& f : faces)
    for (int v : f) remap[v] = 0;
  bool zwarn = false, gamut = false, byte_rgb = false;
  if (mode == 1)
    for (const auto& v : raw)
      for (double c : v.c) byte_rgb = byte_rgb || c > 1.0;
  for (long long i = 0; i < nv; ++i) {
    if (remap[i] < 0) {
      if (warnings)
        warnings->push_back(name + ":" + std::to_string(raw[i].line) + ": vertex " + std::to_string(i) +
                            " is in no face; dropped");
      continue;
    }
    const RawVertex& v = raw[i];
    zwarn = zwarn || v.z != raw[0].z;
    Color3 srgb;
    if (mode == 0) {
      const auto lin = lab_to_linear({v.c[0], v.c[1], v.c[2]});
      for (int k = 0; k < 3; ++k) {
        gamut = gamut || lin[k] < -1e-4 || lin[k] > 1 + 1e-4;
        srgb[k] = static_cast<float>(std::clamp(linear_to_srgb(std::clamp(lin[k], 0.0, 1.0)), 0.0, 1.0));
      }
    } else {
      for (int k = 0; k < 3; ++k) {
        const double c = byte_rgb ? v.c[k] / 255 : v.c[k];
        gamut = gamut || c < 0 || c > 1;
        srgb[k] = static_cast<float>(std::clamp(c, 0.0, 1.0));
      }
    }
    remap[i] = m.add_vertex({v.x, v.y}, srgb);
  }
  if (warnings && zwarn)
    warnings->push_back(name + ": the z coordinates differ between vertices; surf2d meshes are 2D (x and y are used)");
  if (warnings && gamut)
    warnings->push_back(name + ": some colours are outside the sRGB gamut; clamped");
  for (auto& f : faces) {
    for (int& v : f) v = remap[v];
    m.add_face(std::span<const int>(f.data(), f.size()));
  }
  // Edges of the faces, to check neighbour lists.
  std::map<std::pair<int, int>, int> edge_uses;
  for (const auto& f : faces)
    for (size_t k = 0; k < f.size(); ++k) ++edge_uses[{std::min(f[k], f[(k + 1) % f.size()]), std::max(f[k], f[(k + 1) % f.size()])}];
  // Weights (and the tool's edge points, for the edits below).
  std::map<std::pair<int, int>, Vec2> tool_vec;  // version 3: (V, N) -> g
  int not_edges = 0, sharp_edges = 0, snapped = 0;
  for (long long i = 0; i < nv; ++i) {
    if (remap[i] < 0) continue;
    const RawVertex& rv = raw[i];
    const int a = remap[i];
    snapped += rv.snapped;
    for (size_t j = 0; j < rv.nb.size(); ++j) {
      const int b = remap[rv.nb[j]];
      if (b < 0 || !edge_uses.count({std::min(a, b), std::max(a, b)})) {
        ++not_edges;
        continue;
      }
      const Vec2 A = m.positions[a], B = m.positions[b];
      const double len2 = dot(B - A, B - A);
      double d = kDefaultWeight;
      if (version == 3) {
        tool_vec[{a, b}] = rv.vec[j];
        d = len2 > 0 ? 2 * dot(rv.vec[j], B - A) / len2 : kDefaultWeight;
        if (rv.sharp[j] != 0) {
          m.set_sharpness(a, b, kInfiniteSharpness);
          ++sharp_edges;
        }
      } else if (version != 0) {
        d = rv.weight[j];
      }
      m.set_weight(a, b, std::clamp(d, 0.0, 2.0));
    }
  }
  if (warnings) {
    if (not_edges)
      warnings->push_back(name + ": " + std::to_string(not_edges) +
                          " neighbour entries name vertices that share no face edge with theirs; ignored");
    if (sharp_edges)
      warnings->push_back(name + ": " + std::to_string(sharp_edges) +
                          " non-zero per-neighbour sharpness values (unused by the tool) read as sharp creases");
    if (snapped)
      warnings->push_back(name + ": " + std::to_string(snapped) + " vertices carry a display position; ignored");
    if (version == 1)
      warnings->push_back(name + ": version 1 of the format (the tool's 3D setting); z is dropped");
  }
  Warnings vw;
  validate(m, name, &vw);
  if (warnings) warnings->insert(warnings->end(), vw.begin(), vw.end());

  MeshWithEdits out;
  out.edits.scheme = Scheme::Ternary;
  out.edits.space = m.space;
  if (version == 3) {
    // The tool's level-1 net: edge point V + g; face point from the vectors'
    // directions. Our ternary step with the weights above, plus these edits.
    RefineOptions ro;
    ro.scheme = Scheme::Ternary;
    ro.levels = 1;
    Refiner rf(m, ro);
    const auto pos = rf.evaluate(Channel::Position, Refiner::control_positions(m), 2, 1);
    const int n = m.num_vertices();
    const auto ev = rf.edge_vertices(0);
    const int ne = static_cast<int>(ev.size() / 2);
    Box2 box;
    for (const Vec2& p : m.positions) box.add(p);
    const double tol = 1e-9 * std::max({box.x1 - box.x0, box.y1 - box.y0, 1e-300});
    auto move = [&](int vertex, Vec2 target) {
      const Vec2 d = target - Vec2{pos[2 * vertex], pos[2 * vertex + 1]};
      if (norm(d) <= tol) return;
      VertexEdit e;
      e.move = d;
      out.edits.set(1, vertex, e);
    };
    auto vec = [&](int a, int b) {
      auto it = tool_vec.find({a, b});
      return it == tool_vec.end() ? std::optional<Vec2>{} : std::optional<Vec2>{it->second};
    };
    for (int e = 0; e < ne; ++e) {
      const int a = ev[2 * e], b = ev[2 * e + 1];
      if (auto g = vec(a, b)) move(n + 2 * e, m.positions[a] + *g);
      if (auto g = vec(b, a)) move(n + 2 * e + 1, m.positions[b] + *g);
    }
    for (int f = 0; f < m.num_faces(); ++f) {
      const auto fv = m.face(f);
      const int sz = static_cast<int>(fv.size());
      Vec2 C{};
      for (int v : fv) C = C + m.positions[v];
      C = (1.0 / sz) * C;
      for (int k = 0; k < sz; ++k) {
        const int v = fv[k], next = fv[(k + 1) % sz], prev = fv[(k + sz - 1) % sz];
        const auto g1 = vec(v, next), g2 = vec(v, prev);
        if (!g1 || !g2) continue;
        const Vec2 V = m.positions[v];
        const double h1 = 0.5 * norm(m.positions[next] - V), h2 = 0.5 * norm(m.positions[prev] - V);
        const double l1 = norm(*g1), l2 = norm(*g2);
        const Vec2 M1 = l1 > 0 ? V + (h1 / l1) * *g1 : V, M2 = l2 > 0 ? V + (h2 / l2) * *g2 : V;
        const double d1 = h1 > 0 ? l1 / h1 : 0, d2 = h2 > 0 ? l2 / h2 : 0;
        const Vec2 F = (d1 * d2) * C + ((1 - d1) * (1 - d2)) * V + (d1 * (1 - d2)) * M1 + (d2 * (1 - d1)) * M2;
        move(n + 2 * ne + m.face_offsets[f] + k, F);
      }
    }
  }
  out.mesh = std::move(m);
  return out;
}

MeshWithEdits read_lieng_off(const std::filesystem::path& path, Warnings* warnings) {
  return parse_lieng_off(detail::read_file_bytes(path), path.string(), warnings);
}

}  // namespace surf2d
