#include "subdivide/refiner.h"
#include "subdivide/sharpness.h"

#include <algorithm>
#include <limits>
#include <climits>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "core/color.h"
#include "core/errors.h"
#include "core/progress.h"
#include "subdivide/binary_rules.h"
#include "subdivide/detail/catmark_output.h"
#include "subdivide/detail/control_solve.h"
#include "subdivide/detail/face_centroids.h"
#include "subdivide/evaluate.h"
#include "subdivide/limit.h"
#include "subdivide/refine_quad.h"
#include "subdivide/refine_ternary.h"
#include "subdivide/ternary_rules.h"

namespace surf2d {
namespace {

int first_cc(Scheme s) { return s == Scheme::Ternary ? 1 : s == Scheme::Binary ? 2 : 0; }

std::string counts_text(const RefineEstimate& est) {
  std::ostringstream os;
  const size_t n = est.vertices.size() - 1;
  const auto count = [](long long c) {  // estimate_refinement saturates at LLONG_MAX
    return c == std::numeric_limits<long long>::max() ? std::string("over 9.2e18") : std::to_string(c);
  };
  const double mib = est.bytes / (1024.0 * 1024.0);
  os << "level " << n << " would have " << count(est.vertices[n]) << " vertices, " << count(est.faces[n])
     << " faces, " << count(est.corners[n]) << " face corners and " << count(est.edges[n]) << " edges (about ";
  if (mib < 1e15) os << static_cast<long long>(mib) << " MiB)";
  else os << std::scientific << std::setprecision(1) << mib << " MiB)";
  return os.str();
}

}  // namespace

void check_refinement_size(const RefineEstimate& est, const char* what) {
  const double lim = static_cast<double>(INT_MAX);
  for (size_t k = 0; k < est.vertices.size(); ++k) {
    if (static_cast<double>(est.vertices[k]) > lim || 2.0 * static_cast<double>(est.edges[k]) > lim ||
        static_cast<double>(est.corners[k]) > lim || 4.0 * static_cast<double>(est.corners[k]) > lim)
      throw ArgumentError(std::string(what) + ": refinement too large: " + counts_text(est) +
                          "; more than 2^31-1 entries at level " + std::to_string(k) + ". Use fewer levels.");
  }
  if (est.bytes > kRefineMemoryBudget)
    throw ArgumentError(std::string(what) + ": refinement too large: " + counts_text(est) +
                        ", over the 8 GiB budget. Use fewer levels.");
}

double ternary_face_point_entries(const Mesh& mesh, Scheme scheme, bool interpolate_positions) {
  if (scheme != Scheme::Ternary) return 0;
  double sum = 0;
  // Dense rows (n entries per face point) up to the threshold; above it four
  // entries per face point and the centroid as one extended source
  // (detail/face_centroids.h).
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double n = mesh.face_size(f);
    sum += detail::is_factorised_face(mesh.face_size(f)) ? 4 * n + 1 : n * n;
  }
  return interpolate_positions ? 2 * sum : sum;
}

RefineEstimate estimate_refinement(long long V, long long E, long long F, long long C, Scheme scheme, int levels,
                                   double face_point_entries) {
  RefineEstimate est;
  // Every face at least quadruples per level: past 64 levels any count is
  // far beyond 2^63 (and the tables below would have 'levels' entries).
  if (levels > 64)
    throw ArgumentError("refine: " + std::to_string(levels) +
                        " levels asked; at most 64 are possible (any mesh passes 2^31 elements after about 16). "
                        "Use fewer levels.");
  const int n = std::max(levels, first_cc(scheme));
  auto push = [&](long long v, long long e, long long f, long long c) {
    est.vertices.push_back(v);
    est.edges.push_back(e);
    est.faces.push_back(f);
    est.corners.push_back(c);
  };
  // Counts saturate at LLONG_MAX (30 levels of a small mesh exceed 2^63; the
  // estimate only has to say "too large", never overflow).
  const auto add = [](long long a, long long b) {
    long long r;
    return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<long long>::max() : r;
  };
  const auto mul = [](long long a, long long b) {
    long long r;
    return __builtin_mul_overflow(a, b, &r) ? std::numeric_limits<long long>::max() : r;
  };
  push(V, E, F, C);
  for (int k = 0; k < n; ++k) {
    if (scheme == Scheme::Ternary && k == 0)
      push(add(add(V, mul(2, E)), C), add(mul(3, E), mul(3, C)), add(F, mul(2, C)), mul(9, C));
    else push(add(add(V, E), F), add(mul(2, E), C), C, mul(4, C));
    V = est.vertices.back(); E = est.edges.back(); F = est.faces.back(); C = est.corners.back();
  }
  double bytes = 0;
  for (int k = 0; k <= n; ++k) {
    const double v = static_cast<double>(est.vertices[k]), e = static_cast<double>(est.edges[k]),
                 f = static_cast<double>(est.faces[k]), c = static_cast<double>(est.corners[k]);
    if (k < n) bytes += 4 * (f + 4 * c + 6 * e + 2 * v) + 16 * e + 26 * v;  // adjacency + Catmull-Clark table
    else bytes += 4 * (f + c);
    if (k < first_cc(scheme)) bytes += 12 * 4 * (v + e + c);                   // special-step tables
  }
  const double vn = static_cast<double>(est.vertices[n]);
  const double vp = n > 0 ? static_cast<double>(est.vertices[n - 1]) : 0;
  bytes += 8 * 5 * (2 * vn + vp) + 8 * 5 * vn;  // primvar buffers and the returned mesh
  bytes += 12 * face_point_entries;              // ternary face points: an index and a weight each
  est.bytes = bytes;
  return est;
}

int Refiner::first_catmull_clark_level() const { return first_cc(options_.scheme); }

int Refiner::limit_level() const {
  return options_.scheme == Scheme::CatmullClark && options_.interpolate_positions ? 1 : first_catmull_clark_level();
}

void Refiner::factor_control_limit() {
  const Level& L = levels_[0];
  const int n = L.num_vertices;
  std::vector<Eigen::Triplet<double>> trip;
  RowBuilder row;
  for (int v = 0; v < n; ++v) {
    limit_row(L, v, options_.corner_rule, row);
    for (const auto& [i, w] : row.merged()) trip.emplace_back(v, i, w);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  A.makeCompressed();
  auto cs = std::make_shared<ControlSolve>();
  cs->lu.compute(A);
  if (cs->lu.info() != Eigen::Success)
    throw InputError("refine: limit projection for catmull-clark failed: the control mesh's limit matrix is "
                     "singular; refine without interpolate_positions or use the ternary scheme");
  control_solve_ = std::move(cs);
}

Refiner::Refiner(const Mesh& m, const RefineOptions& o) : Refiner(m, o, false) {}

Refiner::Refiner(const Mesh& m, const RefineOptions& o, bool one_shot) : options_(o) {
  if (o.levels < 0) throw ArgumentError("refine: levels must be >= 0 (got " + std::to_string(o.levels) + ")");
  if (m.positions.size() != m.colors.size())
    throw InputError("refine: the mesh has " + std::to_string(m.positions.size()) + " positions but " +
                     std::to_string(m.colors.size()) + " colours");
  if (m.num_faces() <= 0) throw InputError("refine: the control mesh has no faces");
  if (m.face_offsets.empty() || m.face_offsets.back() != static_cast<int>(m.face_vertices.size()))
    throw InputError("refine: face_offsets do not match face_vertices");
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Vec2 p = m.positions[v];
    const Color3 c = m.colors[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(c[0]) || !std::isfinite(c[1]) ||
        !std::isfinite(c[2]))
      throw InputError("refine: vertex " + std::to_string(v) +
                       " has a non-finite position or colour; validate() the mesh first");
  }
  Level L0;
  L0.num_vertices = m.num_vertices();
  L0.face_offsets = m.face_offsets;
  L0.face_verts = m.face_vertices;
  L0.validate();  // faces only: sizes and index ranges
  build_adjacency(L0);
  for (int v = 0; v < L0.num_vertices; ++v)
    if (L0.vert_valence(v) == 0)
      throw InputError("refine: vertex " + std::to_string(v) +
                       " is not used by any face; validate() the mesh first (it removes unused vertices)");
  for (const auto& [key, s] : m.sharpness) {
    const auto [a, b] = key;
    if (!(s >= 0)) throw InputError("refine: edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                    ") has invalid sharpness " + std::to_string(s) + "; use a value >= 0");
    int found = -1;
    if (a >= 0 && a < L0.num_vertices)
      for (int e : L0.edges_of(a))
        if (L0.other_vertex(e, a) == b) found = e;
    if (found < 0)
      throw InputError("refine: sharpness given for (" + std::to_string(a) + ", " + std::to_string(b) +
                       "), which is not an edge of the mesh");
    if (!L0.is_boundary_edge(found)) L0.edge_sharpness[found] = effective_sharpness(s);
  }
  for (const auto& [v, s] : m.corners) {
    if (v < 0 || v >= L0.num_vertices)
      throw InputError("refine: corner sharpness given for vertex " + std::to_string(v) + ", but the mesh has " +
                       std::to_string(L0.num_vertices) + " vertices");
    if (!(s >= 0))
      throw InputError("refine: vertex " + std::to_string(v) + " has invalid corner sharpness " + std::to_string(s) +
                       "; use a value >= 0");
    if (s == 0) continue;
    if (L0.vert_sharpness.empty()) L0.vert_sharpness.assign(static_cast<size_t>(L0.num_vertices), 0.0);
    L0.vert_sharpness[v] = effective_sharpness(s);
  }
  const int built_levels = std::max(o.levels, o.scheme == Scheme::CatmullClark && o.interpolate_positions ? 1 : 0);
  const RefineEstimate est = estimate_refinement(L0.num_vertices, L0.num_edges(), L0.num_faces(), L0.num_corners(),
                                                 o.scheme, built_levels,
                                                 ternary_face_point_entries(m, o.scheme, o.interpolate_positions));
  check_refinement_size(est, "refine");
  control_face_offsets_ = m.face_offsets;
  control_face_verts_ = m.face_vertices;
  if (o.scheme != Scheme::CatmullClark) weights_ = gather_weights(m, L0);  // only the special steps read them
  levels_.reserve(est.vertices.size());
  levels_.push_back(std::move(L0));

  const int n = static_cast<int>(est.vertices.size()) - 1;
  const int fc = first_catmull_clark_level();
  long long est_total = 0;  // progress (core/progress.h): units = estimated faces of the levels built
  for (int k = 1; k <= n; ++k) est_total += est.faces[k];
  ProgressStage progress("preparing " + std::to_string(n) + " level" + (n == 1 ? "" : "s"), est_total);
  const int projection_level = (o.interpolate_positions && o.scheme != Scheme::CatmullClark) ? fc : -1;
  auto need_adj = [&](int k) { return k < n || (k == n && (o.limit || k == projection_level)); };
  steps_.resize(n);
  if (o.scheme == Scheme::Ternary) {
    levels_.push_back(refine_ternary(levels_[0], need_adj(1)));
    progress.add(est.faces[1]);
    steps_[0].special = true;
  } else if (o.scheme == Scheme::Binary) {
    levels_.push_back(refine_quad(levels_[0], true, SharpnessUpdate::Inherit));
    levels_.push_back(refine_quad(levels_[1], need_adj(2), SharpnessUpdate::Inherit));
    progress.add(est.faces[1] + est.faces[2]);
    steps_[0].special = steps_[1].special = true;
  }
  // Each split also gives the next table's neighbours (refine_quad.h), so
  // build_catmark_table() need not look them up.
  FillVectorNoHint<int> neighbours;
  bool have_neighbours = false;
  // One-shot (refiner.h): steps n - 2 and n - 1 both Catmull-Clark (so
  // level n - 1 is the quad split of level n - 2, which has adjacency).
  const bool fused = one_shot && !o.limit && o.levels == n && n >= 2 && n - 2 >= fc && projection_level != n - 1;
  for (int k = fc; k < n; ++k) {
    steps_[k].catmark = have_neighbours ? build_catmark_table(levels_[k], o.corner_rule, std::move(neighbours))
                                        : build_catmark_table(levels_[k], o.corner_rule);
    if (fused && k == n - 2) {
      // Level n - 1 keeps its vertex count only; the last step's table and
      // level n's faces come from level n - 2 (detail/catmark_output.h).
      const Level& G = levels_[k];
      fused_ = std::make_shared<const detail::FusedCatmarkTable>(
          detail::build_fused_catmark_table(G, SharpnessUpdate::Decrement, o.corner_rule));
      Level L, child;
      L.num_vertices = G.num_vertices + G.num_edges() + G.num_faces();
      child.num_vertices = L.num_vertices + 2 * G.num_edges() + 2 * G.num_corners();  // V_L + E_L + F_L
      detail::fused_child_faces(G, child.face_offsets, child.face_verts);
      levels_.push_back(std::move(L));
      levels_.push_back(std::move(child));
      progress.add(est.faces[n - 1] + est.faces[n]);
      break;
    }
    have_neighbours = k + 1 < n;  // (levels k + 1 < n have adjacency: need_adj)
    neighbours = FillVectorNoHint<int>();
    levels_.push_back(refine_quad(levels_[k], need_adj(k + 1), SharpnessUpdate::Decrement,
                                  have_neighbours ? &neighbours : nullptr));
    progress.add(est.faces[k + 1]);
  }
  build_special_tables();
  if (projection_level >= 0) project_limit();
  if (o.interpolate_positions && o.scheme == Scheme::CatmullClark) factor_control_limit();
}

void Refiner::build_special_tables() {
  if (options_.scheme == Scheme::Ternary) {
    steps_[0].tables = build_ternary_tables(levels_[0], weights_);
  } else if (options_.scheme == Scheme::Binary) {
    steps_[0].tables = build_binary_split_tables(levels_[0]);
    steps_[1].tables = build_binary_special_tables(levels_[0], levels_[1], weights_);
  }
}

void Refiner::project_limit() {
  // Limit projection (§6.3.3): after the last special step the one-rings of
  // the control vertices' descendants are disjoint, so each vertex point v can
  // be moved independently so that its limit point is the control point:
  // row_v = (delta_v - sum_{i != v} w_i row_i) / w_v, w = v's limit mask.
  const int p = first_catmull_clark_level();
  const Level& Lp = level_with_adjacency(p);
  StencilTable& T = steps_[p - 1].tables.position;
  const int n0 = levels_[0].num_vertices;
  std::vector<std::vector<std::pair<int, double>>> rows(n0);
  RowBuilder lim, acc;
  for (int v = 0; v < n0; ++v) {
    limit_row(Lp, v, options_.corner_rule, lim);
    const auto& mask = lim.merged();
    double wv = 0;
    for (const auto& [i, w] : mask)
      if (i == v) wv = w;
    acc.clear();
    acc.add(v, 1.0 / wv);
    for (const auto& [i, w] : mask) {
      if (i == v) continue;
      for (int j = T.offsets[i]; j < T.offsets[i + 1]; ++j) acc.add(T.indices[j], -w / wv * T.weights[j]);
    }
    rows[v] = acc.merged();
  }
  StencilTable out;
  out.num_sources = T.num_sources;
  out.reserve(T.num_rows(), T.indices.size() + 16 * static_cast<size_t>(n0));
  for (int r = 0; r < T.num_rows(); ++r) {
    if (r < n0) {
      for (const auto& [i, w] : rows[r]) out.add(i, w);
    } else {
      for (int j = T.offsets[r]; j < T.offsets[r + 1]; ++j) out.add(T.indices[j], T.weights[j]);
    }
    out.end_row();
  }
  T = std::move(out);
}

const Level& Refiner::level(int k) const {
  if (k < 0 || k >= num_levels_built())
    throw ArgumentError("Refiner::level: level " + std::to_string(k) + " is out of range [0, " +
                        std::to_string(num_levels_built() - 1) + "]");
  return levels_[k];
}

const Level& Refiner::level_with_adjacency(int k) const {
  const Level& L = level(k);
  std::lock_guard<std::mutex> lock(mutex_);
  if (L.has_adjacency()) return L;
  // Rebuild the child with derived adjacency from its parent and move the
  // adjacency arrays in (face arrays, and spans onto them, stay valid).
  Level tmp;
  const Level& P = levels_[k - 1];
  if (options_.scheme == Scheme::Ternary && k == 1) tmp = refine_ternary(P, true);
  else
    tmp = refine_quad(P, true, is_special_step(k - 1) ? SharpnessUpdate::Inherit : SharpnessUpdate::Decrement);
  Level& dst = levels_[k];
  dst.face_edges = std::move(tmp.face_edges);
  dst.edge_verts = std::move(tmp.edge_verts);
  dst.edge_faces = std::move(tmp.edge_faces);
  dst.vert_edge_offsets = std::move(tmp.vert_edge_offsets);
  dst.vert_edges = std::move(tmp.vert_edges);
  dst.vert_face_offsets = std::move(tmp.vert_face_offsets);
  dst.vert_faces = std::move(tmp.vert_faces);
  dst.edge_sharpness = std::move(tmp.edge_sharpness);
  dst.vert_boundary = std::move(tmp.vert_boundary);
  return dst;
}

const StencilTable& Refiner::table(int k, Channel c) const {
  if (k < 0 || k >= static_cast<int>(steps_.size()) || !steps_[k].special)
    throw ArgumentError("Refiner::table: step " + std::to_string(k) + " is not a special step");
  return c == Channel::Position ? steps_[k].tables.position : steps_[k].tables.color;
}

const CatmarkTable& Refiner::catmark_table(int k) const {
  if (k < 0 || k >= static_cast<int>(steps_.size()) || steps_[k].special)
    throw ArgumentError("Refiner::catmark_table: step " + std::to_string(k) + " is not a Catmull-Clark step");
  return steps_[k].catmark;
}

void Refiner::update_weights(const Mesh& m) {
  if (m.num_vertices() != levels_[0].num_vertices || m.face_offsets != control_face_offsets_ ||
      m.face_vertices != control_face_verts_)
    throw ArgumentError("Refiner::update_weights: the mesh's faces differ from the refined topology; "
                        "build a new Refiner");
  if (options_.scheme != Scheme::CatmullClark) weights_ = gather_weights(m, levels_[0]);
  {
    std::lock_guard<std::mutex> lock(local_mutex_);
    transposes_.clear();  // the rebuilt tables may read other sources
  }
  build_special_tables();
  if (options_.interpolate_positions && options_.scheme != Scheme::CatmullClark) project_limit();
}

std::vector<double> Refiner::control_positions(const Mesh& m) {
  std::vector<double> out(2 * m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    out[2 * i] = m.positions[i].x;
    out[2 * i + 1] = m.positions[i].y;
  }
  return out;
}

std::vector<double> Refiner::control_colors(const Mesh& m) {
  std::vector<double> out(3 * m.colors.size());
  for (size_t i = 0; i < m.colors.size(); ++i) {
    const auto w = srgb_to_working(m.colors[i], m.space);
    out[3 * i] = w[0];
    out[3 * i + 1] = w[1];
    out[3 * i + 2] = w[2];
  }
  return out;
}

}  // namespace surf2d
