#include "subdivide/stencils.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace surf2d {

double StencilTable::row_sum(int r) const {
  double s = 0;
  for (int i = offsets[r]; i < offsets[r + 1]; ++i) s += weights[i];
  return s;
}

const std::vector<std::pair<int, double>>& RowBuilder::merged() {
  std::sort(entries_.begin(), entries_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  size_t out = 0;
  for (size_t i = 0; i < entries_.size(); ++i) {
    if (out > 0 && entries_[out - 1].first == entries_[i].first) entries_[out - 1].second += entries_[i].second;
    else entries_[out++] = entries_[i];
  }
  entries_.resize(out);
  return entries_;
}

StencilTranspose transpose_stencils(const StencilTable& t) {
  StencilTranspose tr;
  const int n = t.num_sources;
  tr.offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (int i : t.indices) ++tr.offsets[i + 1];
  for (int i = 0; i < n; ++i) tr.offsets[i + 1] += tr.offsets[i];
  tr.rows.resize(t.indices.size());
  std::vector<int> fill(tr.offsets.begin(), tr.offsets.end() - 1);
  for (int r = 0; r < t.num_rows(); ++r)
    for (int j = t.offsets[r]; j < t.offsets[r + 1]; ++j) tr.rows[fill[t.indices[j]]++] = r;
  return tr;
}

void stencil_dependents(const StencilTranspose& tr, std::span<const int> changed, std::vector<int>& out) {
  const size_t first = out.size();
  for (int s : changed)
    for (int j = tr.offsets[s]; j < tr.offsets[s + 1]; ++j) out.push_back(tr.rows[j]);
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

std::vector<int> changed_rows(const StencilTable& a, const StencilTable& b) {
  std::vector<int> out;
  if (a.num_rows() != b.num_rows()) {
    out.resize(std::max(a.num_rows(), b.num_rows()));
    for (size_t r = 0; r < out.size(); ++r) out[r] = static_cast<int>(r);
    return out;
  }
  for (int r = 0; r < a.num_rows(); ++r) {
    const int n = a.row_size(r);
    if (n != b.row_size(r)) {
      out.push_back(r);
      continue;
    }
    const int ja = a.offsets[r], jb = b.offsets[r];
    if (!std::equal(a.indices.begin() + ja, a.indices.begin() + ja + n, b.indices.begin() + jb) ||
        (n > 0 && std::memcmp(a.weights.data() + ja, b.weights.data() + jb, sizeof(double) * n) != 0))
      out.push_back(r);
  }
  return out;
}

namespace {
CatmarkTable catmark_table(const Level& L, CornerRule corner_rule, FillVectorNoHint<int>* given);
}  // namespace

CatmarkTable build_catmark_table(const Level& L, CornerRule corner_rule) {
  return catmark_table(L, corner_rule, nullptr);
}

CatmarkTable build_catmark_table(const Level& L, CornerRule corner_rule, FillVectorNoHint<int>&& neighbours) {
  if (neighbours.size() != L.vert_edges.size())
    throw std::logic_error("build_catmark_table: the given neighbours do not match the level's vertex edges");
  return catmark_table(L, corner_rule, &neighbours);
}

namespace {
CatmarkTable catmark_table(const Level& L, CornerRule corner_rule, FillVectorNoHint<int>* given) {
  CatmarkTable t;
  const int E = L.num_edges(), V = L.num_vertices;
  t.edge_t.resize(E);
  // Without sharp interior edges only boundary and corner vertices can take
  // another rule than the smooth one, and the per-vertex scan of incident
  // edges below is skipped for the others.
  bool interior_sharp = false;
  // (Boundary edges are infinitely sharp in every level, level.h, so their
  // fraction is 1 without looking at edge_faces.)
  for (int e = 0; e < E; ++e) {
    const double s = L.edge_sharpness[e];
    t.edge_t[e] = edge_sharp_fraction(s);
    interior_sharp = interior_sharp || (s > 0 && !L.is_boundary_edge(e));
  }
  if (given) {
    t.neighbours = std::move(*given);
  } else {
    t.neighbours.resize(L.vert_edges.size());
    // other_vertex() without its branch (v is one of the two ends; which one
    // is unpredictable): a ^ b ^ v is the other.
    const int* ev = L.edge_verts.data();
    const int* ve = L.vert_edges.data();
    const int* veo = L.vert_edge_offsets.data();
    int* nb = t.neighbours.data();
    for (int v = 0; v < V; ++v)
      for (int j = veo[v]; j < veo[v + 1]; ++j) nb[j] = ev[2 * ve[j]] ^ ev[2 * ve[j] + 1] ^ v;
  }
  t.rule_index.assign(V, -1);
  std::vector<double> sharp;
  for (int v = 0; v < V; ++v) {
    const double corner = L.vertex_sharpness(v);
    bool any = L.vert_boundary[v] != 0 || corner > 0;
    auto edges = L.edges_of(v);
    if (interior_sharp)
      for (int e : edges) any = any || L.edge_sharpness[e] > 0;
    if (!any) continue;
    sharp.clear();
    for (int e : edges) sharp.push_back(L.edge_sharpness[e]);
    VertexClass vc = classify_vertex(sharp, is_sharp_corner(L, v, corner_rule), corner);
    // store crease neighbours as vertex ids instead of local edge indices
    for (int k = 0; k < 2; ++k)
      if (vc.crease[k] >= 0) vc.crease[k] = L.other_vertex(edges[vc.crease[k]], v);
    const bool plain = vc.parent == VertexRule::Smooth && vc.child == VertexRule::Smooth;
    if (plain) continue;
    t.rule_index[v] = static_cast<int>(t.classes.size());
    t.classes.push_back(vc);
  }
  return t;
}
}  // namespace

}  // namespace surf2d
