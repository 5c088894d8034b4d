// The channel-independent phases of the rasteriser (detail/raster_geometry.h).
#include "gradmesh/detail/raster_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/errors.h"
#include "core/face_triangles.h"
#include "core/parallel.h"
#include "gradmesh/folds.h"

namespace surf2d::detail {
namespace {

/// Coverage within this distance of 0 or 1 snaps to exactly 0 or 1.
constexpr double kCoverageSnap = 1e-9;

inline int log2_int(int t) {
  int k = 0;
  while ((1 << k) < t) ++k;
  return k;
}

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

int stride_of(const RasterMesh& m) { return m.stride > 0 ? m.stride : m.channels; }

}  // namespace

void check_raster_input(const RasterMesh& m, const RasterOptions& o) {
  validate_view(o.view);
  validate_size(o.width, o.height);
  if (o.tile_size < 8 || o.tile_size > 1024 || (o.tile_size & (o.tile_size - 1)) != 0)
    throw ArgumentError("rasterize: tile size " + std::to_string(o.tile_size) + " must be a power of two in 8..1024");
  check_threads(o.threads, "rasterize: RasterOptions::threads");
  const RasterOptions::Window& w = o.window;
  if (!(w.x0 == 0 && w.y0 == 0 && w.x1 == 0 && w.y1 == 0) &&
      (w.empty() || w.x0 < 0 || w.y0 < 0 || w.x1 > o.width || w.y1 > o.height))
    throw ArgumentError("rasterize: window [" + std::to_string(w.x0) + ", " + std::to_string(w.x1) + ") x [" +
                        std::to_string(w.y0) + ", " + std::to_string(w.y1) + ") is not a non-empty part of the " +
                        std::to_string(o.width) + " x " + std::to_string(o.height) +
                        " image; give 0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height (all 0: the whole image)");
  if (m.channels < 1 || m.channels > kMaxRasterChannels)
    throw ArgumentError("rasterize: " + std::to_string(m.channels) + " channels per vertex; give 1.." +
                        std::to_string(kMaxRasterChannels));
  if (m.stride != 0 && m.stride < m.channels)
    throw ArgumentError("rasterize: stride " + std::to_string(m.stride) + " is smaller than the " +
                        std::to_string(m.channels) + " channels per vertex");
  if (m.values == nullptr && m.num_vertices() > 0)
    throw ArgumentError("rasterize: the mesh has " + std::to_string(m.num_vertices()) + " vertices but no values");
  const int nv = m.num_vertices();
  if (m.face_offsets.empty() || m.face_offsets.front() != 0 ||
      m.face_offsets.back() != static_cast<int>(m.face_vertices.size()))
    throw ArgumentError("rasterize: face_offsets of the mesh do not match face_vertices");
  if (!m.weld.empty()) {
    if (static_cast<int>(m.weld.size()) != nv)
      throw ArgumentError("rasterize: " + std::to_string(m.weld.size()) + " point labels (weld) for " +
                          std::to_string(nv) + " vertices");
    for (int v = 0; v < nv; ++v)
      if (m.weld[v] < 0 || m.weld[v] >= nv)
        throw ArgumentError("rasterize: vertex " + std::to_string(v) + " has point label " + std::to_string(m.weld[v]) +
                            " outside 0.." + std::to_string(nv - 1));
  }
  for (int f = 0; f < m.num_faces(); ++f) {
    const int n = m.face_offsets[f + 1] - m.face_offsets[f];
    if (n < 3)
      throw ArgumentError("rasterize: face " + std::to_string(f) + " has " + std::to_string(n) +
                          " vertices (at least 3 needed)");
    for (int k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k)
      if (m.face_vertices[k] < 0 || m.face_vertices[k] >= nv)
        throw ArgumentError("rasterize: face " + std::to_string(f) + " refers to vertex " +
                            std::to_string(m.face_vertices[k]) + " of " + std::to_string(nv));
  }
}

RasterGeometry build_raster_geometry(const RasterMesh& m, const RasterOptions& o) {
  RasterGeometry s;
  const int nv = m.num_vertices(), nf = m.num_faces(), nc = m.channels, st = stride_of(m);
  s.num_vertices = nv;
  const int threads = o.threads;
  const double sx = o.width / (o.view.x1 - o.view.x0), sy = o.height / (o.view.y1 - o.view.y0);

  // Which faces are drawn (finite positions and values), triangle and
  // centroid numbering.
  std::vector<int> tri_start(nf + 1, 0), centroid_id(nf, -1);
  std::vector<std::uint8_t> vertex_ok(nv);
  for_range(threads, size_t(nv), size_t{4096}, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      bool ok = finite(m.positions[v]);
      const double* x = m.values + v * st;
      for (int k = 0; k < nc; ++k) ok = ok && std::isfinite(x[k]);
      vertex_ok[v] = ok;
    }
  });
  // Triangle count per face in parallel (0 when not drawn), then prefix sums.
  for_range(threads, size_t(nf), size_t{4096}, [&](size_t fb, size_t fe) {
    for (size_t f = fb; f < fe; ++f) {
      const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
      bool ok = true;
      for (int k = 0; k < n && ok; ++k) ok = vertex_ok[m.face_vertices[b + k]];
      tri_start[f + 1] = ok ? face_triangle_count(n) : 0;
    }
  });
  int extra = 0;
  for (int f = 0; f < nf; ++f) {
    const int count = tri_start[f + 1];
    if (count > 0 && face_uses_centroid(m.face_offsets[f + 1] - m.face_offsets[f])) {
      centroid_id[f] = nv + extra++;
      s.centroid_face.push_back(f);
    }
    tri_start[f + 1] = tri_start[f] + count;
  }
  s.pix.resize(nv + extra);
  for_range(threads, size_t(nv), size_t{4096}, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      const Vec2 p = m.positions[v];
      s.pix[v] = {(p.x - o.view.x0) * sx, (p.y - o.view.y0) * sy};
    }
  });
  const int ntri = tri_start[nf];
  s.tris.resize(ntri);
  s.flags.assign(ntri, 0);
  for_range(threads, size_t(nf), size_t{2048}, [&](size_t fb, size_t fe) {
    for (size_t f = fb; f < fe; ++f) {
      const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
      if (tri_start[f + 1] == tri_start[f]) continue;
      const int* fv = m.face_vertices.data() + b;
      if (face_uses_centroid(n)) {  // centroid: average position
        double x = 0, y = 0;
        for (int k = 0; k < n; ++k) x += m.positions[fv[k]].x, y += m.positions[fv[k]].y;
        s.pix[centroid_id[f]] = {(x / n - o.view.x0) * sx, (y / n - o.view.y0) * sy};
      }
      for (int t = 0; t < face_triangle_count(n); ++t) {
        int slots[3];
        face_triangle_corners(n, t, slots);
        RasterTri& tri = s.tris[tri_start[f] + t];
        for (int k = 0; k < 3; ++k) tri.v[k] = slots[k] < 0 ? centroid_id[f] : fv[slots[k]];
        tri.face = static_cast<int>(f);
        const double a2 = cross(s.pix[tri.v[1]] - s.pix[tri.v[0]], s.pix[tri.v[2]] - s.pix[tri.v[0]]);
        s.flags[tri_start[f] + t] = a2 > 0 ? kPositive : a2 < 0 ? kNegative : 0;
      }
    }
  });

  // Orientation of each triangle (kPositive / kNegative flags, set above):
  // a triangle that opposes the majority orientation (gradmesh/folds.h; the
  // total area is summed only to break a tie) or is degenerate is "folded".
  long long positive = 0, negative = 0;
  for (std::uint8_t g : s.flags) positive += (g & kPositive) != 0, negative += (g & kNegative) != 0;
  double total = 0;
  if (positive == negative)
    for (const RasterTri& t : s.tris) {
      const double a2 = cross(s.pix[t.v[1]] - s.pix[t.v[0]], s.pix[t.v[2]] - s.pix[t.v[0]]);
      if (std::isfinite(a2)) total += a2;
    }
  const std::uint8_t majority = majority_orientation(positive, negative, total) > 0 ? kPositive : kNegative;
  for (int t = 0; t < ntri; ++t)
    if (!(s.flags[t] & majority)) s.flags[t] |= kFolded;  // opposes(area2, majority)

  // Boundary edges: directed edges a->b of drawn faces whose count exceeds
  // that of b->a (found through a CSR of each point's outgoing edges; points
  // are vertices, or their weld labels).
  const bool welded = !m.weld.empty();
  auto point = [&](int v) { return welded ? m.weld[v] : v; };
  std::vector<int> out_start(nv + 1, 0);
  for (int f = 0; f < nf; ++f) {
    if (tri_start[f + 1] == tri_start[f]) continue;
    for (int k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) ++out_start[point(m.face_vertices[k]) + 1];
  }
  for (int v = 0; v < nv; ++v) out_start[v + 1] += out_start[v];
  // (+ 8 entries of padding, -1: count_edges() reads 8 entries from any start)
  std::vector<int> out_to(static_cast<size_t>(out_start[nv]) + 8, -1);
  // With weld labels, also the vertices of each outgoing edge (for the seams).
  const bool seams = welded && o.antialias_seams;
  std::vector<int> out_from_vertex(seams ? out_to.size() : 0), out_to_vertex(seams ? out_to.size() : 0);
  {
    std::vector<int> cursor(out_start.begin(), out_start.end() - 1);
    for (int f = 0; f < nf; ++f) {
      if (tri_start[f + 1] == tri_start[f]) continue;
      const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
      for (int k = 0; k < n; ++k) {
        const int va = m.face_vertices[b + k], vb = m.face_vertices[b + (k + 1) % n];
        const int j = cursor[point(va)]++;
        out_to[j] = point(vb);
        if (seams) out_from_vertex[j] = va, out_to_vertex[j] = vb;
      }
    }
  }
  // Edges p->q among p's outgoing ones. Up to 8 (nearly every point) in a
  // loop of fixed length: the variable trip counts mispredicted at their
  // exits, about once an edge.
  auto count_edges = [&](int p, int q) {
    const int b = out_start[p], len = out_start[p + 1] - b;
    const int* to = out_to.data() + b;
    int c = 0;
    if (len <= 8) {
#if defined(__SSE2__)
      // 8 entries in two compares; the first len lanes count
      const __m128i qv = _mm_set1_epi32(q);
      const __m128i lo = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(to)), qv);
      const __m128i hi = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(to + 4)), qv);
      const int bits = _mm_movemask_ps(_mm_castsi128_ps(lo)) | (_mm_movemask_ps(_mm_castsi128_ps(hi)) << 4);
      unsigned v = static_cast<unsigned>(bits) & ((1u << len) - 1u);  // (8-bit popcount without a libgcc call)
      v = v - ((v >> 1) & 0x55u);
      v = (v & 0x33u) + ((v >> 2) & 0x33u);
      return static_cast<int>((v + (v >> 4)) & 0x0fu);
#else
      for (int j = 0; j < 8; ++j) c += (j < len) & (to[j] == q);
#endif
    } else {
      for (int j = 0; j < len; ++j) c += to[j] == q;
    }
    return c;
  };
  // Per face edge a->b: net multiplicity #(a->b) - #(b->a).
  std::vector<std::vector<RasterSegment>> chunk_segments, chunk_seams;
  // (segments are concatenated in face order whatever the chunk; 4096 shares
  // a 1080p tessellation's ~22k faces out evenly on 2 threads)
  const size_t chunk = 4096;
  chunk_segments.resize((nf + chunk - 1) / chunk);
  chunk_seams.resize(chunk_segments.size());
  for_range(threads, chunk_segments.size(), size_t{1}, [&](size_t cb, size_t ce) {
    for (size_t c = cb; c < ce; ++c) {
      const int f1 = static_cast<int>(std::min<size_t>(nf, (c + 1) * chunk));
      for (int f = static_cast<int>(c * chunk); f < f1; ++f) {
        if (tri_start[f + 1] == tri_start[f]) continue;
        const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
        for (int k = 0; k < n; ++k) {
          const int va = m.face_vertices[b + k], vb = m.face_vertices[b + (k + 1) % n];
          const int pa = point(va), pb = point(vb);
          const int ab = count_edges(pa, pb), ba = count_edges(pb, pa);
          if (ab == ba) {
            // Interior: a colour seam unless an edge b->a runs through the
            // same two vertices (recorded once, from its lower point).
            if (seams && pa < pb) {
              bool same = false;
              for (int j = out_start[pb]; j < out_start[pb + 1]; ++j)
                same |= out_to[j] == pa && out_from_vertex[j] == vb && out_to_vertex[j] == va;
              if (!same) chunk_seams[c].push_back({s.pix[va], s.pix[vb], 1.0});
            }
            continue;
          }
          s.flags[tri_start[f] + face_edge_triangle(n, k)] |= kBoundary;
          if (ab > ba)  // each of the ab copies carries its share of the net count
            chunk_segments[c].push_back({s.pix[va], s.pix[vb], static_cast<double>(ab - ba) / ab});
        }
      }
    }
  });
  for (auto& cs : chunk_segments) s.segments.insert(s.segments.end(), cs.begin(), cs.end());
  for (auto& cs : chunk_seams) s.seams.insert(s.seams.end(), cs.begin(), cs.end());
  return s;
}

// ---- phase 2: coverage --------------------------------------------------------

namespace {

// Adds the signed area of the part of segment (a, b) inside rows [r0, r1) to
// acc (rows of `stride` cells, cell c of row r at acc[(r - r0) * stride + c]).
// x is already clamped to [0, W].
void accumulate(Vec2 a, Vec2 b, double w, int r0, int r1, int width, double* acc, int stride) {
  if (a.y == b.y) return;
  const double ylo = std::max(std::min(a.y, b.y), static_cast<double>(r0));
  const double yhi = std::min(std::max(a.y, b.y), static_cast<double>(r1));
  if (!(ylo < yhi)) return;
  const double dxdy = (b.x - a.x) / (b.y - a.y);
  const double dir = (b.y > a.y ? 1.0 : -1.0) * w;
  auto x_at = [&](double y) { return std::clamp(a.x + (y - a.y) * dxdy, 0.0, static_cast<double>(width)); };
  for (int r = static_cast<int>(std::floor(ylo)); r < r1 && r < yhi; ++r) {
    const double ya = std::max(ylo, static_cast<double>(r)), yb = std::min(yhi, static_cast<double>(r + 1));
    if (!(ya < yb)) continue;
    double* row = acc + static_cast<size_t>(r - r0) * stride;
    const double xa = x_at(ya), xb = x_at(yb);
    const double dy = (yb - ya) * dir;
    const double xl = std::min(xa, xb), xr = std::max(xa, xb);
    int c0 = static_cast<int>(std::floor(xl)), c1 = static_cast<int>(std::floor(xr));
    if (c0 == c1 || xl == xr) {
      const double mid = 0.5 * (xa + xb) - c0;
      row[c0] += dy * (1 - mid);
      row[c0 + 1] += dy * mid;
      continue;
    }
    // Split at integer x; within [xl, xr] the segment is linear in x.
    const double dydx = dy / (xr - xl);  // signed dy per unit x
    for (int c = c0; c <= c1; ++c) {
      const double cl = std::max(xl, static_cast<double>(c)), cr = std::min(xr, static_cast<double>(c + 1));
      if (!(cl < cr)) continue;
      const double piece = (cr - cl) * dydx;
      const double mid = 0.5 * (cl + cr) - c;
      row[c] += piece * (1 - mid);
      row[c + 1] += piece * mid;
    }
  }
}

// Splits at x = 0 and x = W so that clamping x projects the outside parts
// onto the image's side lines (which preserves the winding inside).
template <class Fn>
void split_x(const RasterSegment& s, int width, const Fn& fn) {
  double ts[4] = {0, 0, 0, 1};
  int n = 1;
  const double dx = s.b.x - s.a.x;
  if (dx != 0) {
    for (double xc : {0.0, static_cast<double>(width)}) {
      const double t = (xc - s.a.x) / dx;
      if (t > 0 && t < 1) ts[n++] = t;
    }
  }
  if (n == 3 && ts[2] < ts[1]) std::swap(ts[1], ts[2]);
  ts[n] = 1;
  auto at = [&](double t) {
    if (t == 0) return s.a;
    if (t == 1) return s.b;
    return Vec2{s.a.x + t * dx, s.a.y + t * (s.b.y - s.a.y)};
  };
  for (int i = 0; i < n; ++i) {
    Vec2 p = at(ts[i]), q = at(ts[i + 1]);
    p.x = std::clamp(p.x, 0.0, static_cast<double>(width));
    q.x = std::clamp(q.x, 0.0, static_cast<double>(width));
    fn(p, q);
  }
}

}  // namespace

CoverageBands::CoverageBands(const RasterGeometry& s, const RasterOptions& o)
    : segments_(&s.segments), width_(o.width), height_(o.height), rows_(o.tile_size) {
  const int H = o.height, T = o.tile_size;
  const int bands = (H + T - 1) / T;
  // Bin segment indices to bands (ascending, so accumulation order is fixed).
  std::vector<int> count(bands + 1, 0);
  auto range = [&](const RasterSegment& g, int& b0, int& b1) {
    if (!finite(g.a) || !finite(g.b) || g.a.y == g.b.y) return false;
    const double ylo = std::min(g.a.y, g.b.y), yhi = std::max(g.a.y, g.b.y);
    if (yhi <= 0 || ylo >= H) return false;
    b0 = floor_clamped(ylo, 0, H - 1) / T;
    b1 = floor_clamped(yhi, 0, H - 1) / T;
    return true;
  };
  for (const RasterSegment& g : s.segments) {
    int b0, b1;
    if (range(g, b0, b1))
      for (int b = b0; b <= b1; ++b) ++count[b + 1];
  }
  for (int b = 0; b < bands; ++b) count[b + 1] += count[b];
  start_ = count;
  ids_.resize(count[bands]);
  for (size_t i = 0; i < s.segments.size(); ++i) {
    int b0, b1;
    if (range(s.segments[i], b0, b1))
      for (int b = b0; b <= b1; ++b) ids_[count[b]++] = static_cast<int>(i);
  }
}

void CoverageBands::band(int band, std::vector<double>& acc, float* out) const {
  const int W = width_, stride = W + 2;
  const int r0 = band * rows_, r1 = std::min(height_, r0 + rows_);
  // (the band's own rows: an image lower than a tile clears no more; the
  // cells past them stay zero, as the contract wants)
  if (acc.size() < static_cast<size_t>(r1 - r0) * stride) acc.resize(static_cast<size_t>(r1 - r0) * stride, 0.0);
  const std::vector<RasterSegment>& segs = *segments_;
  for (int k = start_[band]; k < start_[band + 1]; ++k) {
    const RasterSegment& g = segs[ids_[k]];
    split_x(g, W, [&](Vec2 p, Vec2 q) { accumulate(p, q, g.weight, r0, r1, W, acc.data(), stride); });
  }
  for (int r = r0; r < r1; ++r) {
    double* row = acc.data() + static_cast<size_t>(r - r0) * stride;
    float* o = out + static_cast<size_t>(r - r0) * W;
    double sum = 0;
    row[W] = row[W + 1] = 0.0;
    auto snapped = [](double sum) {
      double a = std::fabs(sum);
      a = a >= 1 - kCoverageSnap ? 1.0 : a <= kCoverageSnap ? 0.0 : a;
      return static_cast<float>(a);
    };
    float current = snapped(sum);
    int c = 0;
    for (; c + 4 <= W; c += 4) {  // (acc is left zero for the next band)
#if defined(__SSE2__)
      // (the bit test below in two loads and a compare of 16-byte lanes)
      const __m128i any = _mm_or_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + c)),
                                       _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + c + 2)));
      if (_mm_movemask_epi8(_mm_cmpeq_epi8(any, _mm_setzero_si128())) == 0xffff) {
        _mm_storeu_ps(o + c, _mm_set1_ps(current));
        continue;
      }
#else
      std::uint64_t bits[4];
      std::memcpy(bits, row + c, sizeof bits);
      if ((bits[0] | bits[1] | bits[2] | bits[3]) == 0) {  // no edge in these cells: the sum stays
        o[c] = o[c + 1] = o[c + 2] = o[c + 3] = current;
        continue;
      }
#endif
      for (int k = c; k < c + 4; ++k) {
        sum += row[k];
        row[k] = 0.0;
        o[k] = snapped(sum);
      }
      current = snapped(sum);
    }
    for (; c < W; ++c) {
      sum += row[c];
      row[c] = 0.0;
      o[c] = snapped(sum);
    }
  }
}

// ---- phase 3: binning ---------------------------------------------------------

namespace {

// Tile range (tx0, tx1, ty0, ty1) of the pixel squares a box [x0, x1] x
// [y0, y1] touches; false when it misses the image.
bool box_tile_range(double x0, double x1, double y0, double y1, int W, int H, int shift, int r[4]) {
  if (!(x1 >= 0 && y1 >= 0 && x0 < W && y0 < H)) return false;  // also NaN
  r[0] = floor_clamped(x0, 0, W - 1) >> shift;
  r[1] = floor_clamped(x1, 0, W - 1) >> shift;
  r[2] = floor_clamped(y0, 0, H - 1) >> shift;
  r[3] = floor_clamped(y1, 0, H - 1) >> shift;
  return true;
}

// Tile range of triangle t (its bounding box).
bool tile_range(const RasterGeometry& s, const RasterTri& t, int W, int H, int shift, int r[4]) {
  const Vec2 a = s.pix[t.v[0]], b = s.pix[t.v[1]], c = s.pix[t.v[2]];
  return box_tile_range(std::min({a.x, b.x, c.x}), std::max({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}),
                        std::max({a.y, b.y, c.y}), W, H, shift, r);
}

}  // namespace

RasterBins bin_raster_triangles(const RasterGeometry& s, const RasterOptions& o) {
  RasterBins bins;
  const int W = o.width, H = o.height, T = o.tile_size;
  bins.tiles_x = (W + T - 1) / T, bins.tiles_y = (H + T - 1) / T;
  const int shift = log2_int(T);
  const size_t ntiles = static_cast<size_t>(bins.tiles_x) * bins.tiles_y;
  const size_t ntri = s.tris.size();
  if (ntiles == 1) {
    // One tile (an image no larger than a tile: the shading surfaces'
    // windows): its list is every triangle whose box meets the image, in
    // order, as below without the per-tile counts.
    std::vector<std::uint8_t> keep(ntri);
    for_range(o.threads, ntri, size_t{16384}, [&](size_t b, size_t e) {
      for (size_t t = b; t < e; ++t) {  // (box_tile_range()'s test)
        const RasterTri& tri = s.tris[t];
        const Vec2 a = s.pix[tri.v[0]], p = s.pix[tri.v[1]], c = s.pix[tri.v[2]];
        const double x0 = std::min({a.x, p.x, c.x}), x1 = std::max({a.x, p.x, c.x});
        const double y0 = std::min({a.y, p.y, c.y}), y1 = std::max({a.y, p.y, c.y});
        keep[t] = x1 >= 0 && y1 >= 0 && x0 < W && y0 < H;
      }
    });
    bins.start.assign(2, 0);
    bins.tris.reserve(ntri);
    for (size_t t = 0; t < ntri; ++t)
      if (keep[t]) bins.tris.push_back(static_cast<int>(t));
    bins.start[1] = static_cast<int>(bins.tris.size());
  } else {
    // (~44k triangles at 1080p: 11 pieces, not 3, for 2 threads)
    const size_t nchunks = std::max<size_t>(1, std::min<size_t>(64, (ntri + 4095) / 4096));
    const size_t chunk = (ntri + nchunks - 1) / nchunks;
    std::vector<int> counts(nchunks * ntiles, 0);
    // Tile range per triangle (tx0, tx1, ty0, ty1); tx0 = 0xffff: misses the image.
    std::vector<std::array<std::uint16_t, 4>> ranges(ntri);
    for_range(o.threads, nchunks, size_t{1}, [&](size_t cb, size_t ce) {
      for (size_t c = cb; c < ce; ++c) {
        int* cnt = counts.data() + c * ntiles;
        for (size_t t = c * chunk; t < std::min(ntri, (c + 1) * chunk); ++t) {
          int r[4];
          if (!tile_range(s, s.tris[t], W, H, shift, r)) {
            ranges[t][0] = 0xffff;
            continue;
          }
          for (int k = 0; k < 4; ++k) ranges[t][k] = static_cast<std::uint16_t>(r[k]);
          for (int ty = r[2]; ty <= r[3]; ++ty)
            for (int tx = r[0]; tx <= r[1]; ++tx) ++cnt[static_cast<size_t>(ty) * bins.tiles_x + tx];
        }
      }
    });
    // Offsets: tile-major, chunk-minor, so each tile's list is in triangle order.
    bins.start.assign(ntiles + 1, 0);
    std::vector<int> cursor(nchunks * ntiles);
    long long total = 0;
    for (size_t tile = 0; tile < ntiles; ++tile) {
      bins.start[tile] = static_cast<int>(total);
      for (size_t c = 0; c < nchunks; ++c) {
        cursor[c * ntiles + tile] = static_cast<int>(total);
        total += counts[c * ntiles + tile];
      }
    }
    if (total > std::numeric_limits<int>::max())
      throw ArgumentError("rasterize: too many triangle-tile pairs (" + std::to_string(total) +
                          "); use a larger tile size or fewer refinement levels");
    bins.start[ntiles] = static_cast<int>(total);
    bins.tris.resize(total);
    for_range(o.threads, nchunks, size_t{1}, [&](size_t cb, size_t ce) {
      for (size_t c = cb; c < ce; ++c) {
        int* cur = cursor.data() + c * ntiles;
        for (size_t t = c * chunk; t < std::min(ntri, (c + 1) * chunk); ++t) {
          const auto& r = ranges[t];
          if (r[0] == 0xffff) continue;
          for (int ty = r[2]; ty <= r[3]; ++ty)
            for (int tx = r[0]; tx <= r[1]; ++tx)
              bins.tris[cur[static_cast<size_t>(ty) * bins.tiles_x + tx]++] = static_cast<int>(t);
        }
      }
    });
  }
  // Colour seams per tile (few: serial), by the pixel squares their box touches.
  bins.seam_start.assign(ntiles + 1, 0);
  auto seam_tiles = [&](const RasterSegment& g, int r[4]) {
    return box_tile_range(std::min(g.a.x, g.b.x), std::max(g.a.x, g.b.x), std::min(g.a.y, g.b.y),
                          std::max(g.a.y, g.b.y), W, H, shift, r);
  };
  for (const RasterSegment& g : s.seams) {
    int r[4];
    if (!seam_tiles(g, r)) continue;
    for (int ty = r[2]; ty <= r[3]; ++ty)
      for (int tx = r[0]; tx <= r[1]; ++tx) ++bins.seam_start[static_cast<size_t>(ty) * bins.tiles_x + tx + 1];
  }
  for (size_t tile = 0; tile < ntiles; ++tile) bins.seam_start[tile + 1] += bins.seam_start[tile];
  bins.seam_ids.resize(bins.seam_start[ntiles]);
  {
    std::vector<int> cur(bins.seam_start.begin(), bins.seam_start.end() - 1);
    for (size_t i = 0; i < s.seams.size(); ++i) {
      int r[4];
      if (!seam_tiles(s.seams[i], r)) continue;
      for (int ty = r[2]; ty <= r[3]; ++ty)
        for (int tx = r[0]; tx <= r[1]; ++tx)
          bins.seam_ids[cur[static_cast<size_t>(ty) * bins.tiles_x + tx]++] = static_cast<int>(i);
    }
  }
  return bins;
}

}  // namespace surf2d::detail
