// The rasteriser. Three phases, each a parallel loop whose outputs do not
// depend on how the work is split (so serial == parallel bit for bit):
//   1. setup: pixel-space vertices, triangles (in face order), boundary edges;
//   2. coverage: per band of rows, the boundary edges' signed trapezoid areas
//      are accumulated per cell and prefix-summed along each row;
//   3. colour: per tile, triangles binned to the tile (ascending index) are
//      scan-converted at pixel centres (later triangles overwrite earlier
//      ones), and partially covered pixels whose centre is outside the mesh
//      take the colour of the nearest point of a boundary (or folded) triangle.
#include "gradmesh/rasterize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/face_triangles.h"
#include "core/geometry.h"
#include "core/parallel.h"
#include "core/srgb_encoder.h"

namespace surf2d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Coverage within this distance of 0 or 1 snaps to exactly 0 or 1.
constexpr double kCoverageSnap = 1e-9;

// floor(x) and ceil(x) clamped to [lo, hi], without libm calls (NaN -> lo).
// Branch-free (maxsd / minsd): the arguments are unpredictable per triangle.
inline int floor_clamped(double x, int lo, int hi) {
  const double dlo = lo, dhi = hi;
  x = x > dlo ? x : dlo;
  x = x < dhi ? x : dhi;
  const int i = static_cast<int>(x);
  return i - (x < i);
}
inline int ceil_clamped(double x, int lo, int hi) {
  const double dlo = lo, dhi = hi;
  x = x > dlo ? x : dlo;
  x = x < dhi ? x : dhi;
  const int i = static_cast<int>(x);
  return i + (x > i);
}
inline int log2_int(int t) {
  int k = 0;
  while ((1 << k) < t) ++k;
  return k;
}

struct Tri {
  int v[3];
  int face;
};

enum TriFlag : std::uint8_t { kBoundary = 1, kFolded = 2, kPositive = 4, kNegative = 8 };

struct Segment {
  Vec2 a, b;      // pixel coordinates
  double weight;  // net multiplicity of the directed boundary edge
};

struct Setup {
  std::vector<Vec2> pix;                     // pixel-space vertices (+ centroids)
  std::vector<std::array<float, 3>> color;   // working-space colours (+ centroids)
  std::vector<Tri> tris;
  std::vector<std::uint8_t> flags;           // TriFlag per triangle
  std::vector<Segment> segments;             // boundary edges
};

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

void check_mesh(const RefinedMesh& m) {
  const int nv = m.num_vertices();
  if (m.colors.size() != m.positions.size())
    throw ArgumentError("rasterize: the refined mesh has " + std::to_string(m.positions.size()) +
                        " positions but " + std::to_string(m.colors.size()) + " colours");
  if (m.face_offsets.empty() || m.face_offsets.front() != 0 ||
      m.face_offsets.back() != static_cast<int>(m.face_vertices.size()))
    throw ArgumentError("rasterize: face_offsets of the refined mesh do not match face_vertices");
  for (int f = 0; f < m.num_faces(); ++f) {
    const int n = m.face_offsets[f + 1] - m.face_offsets[f];
    if (n < 3)
      throw ArgumentError("rasterize: refined face " + std::to_string(f) + " has " + std::to_string(n) +
                          " vertices (at least 3 needed)");
    for (int k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k)
      if (m.face_vertices[k] < 0 || m.face_vertices[k] >= nv)
        throw ArgumentError("rasterize: refined face " + std::to_string(f) + " refers to vertex " +
                            std::to_string(m.face_vertices[k]) + " of " + std::to_string(nv));
  }
}

// Phase 1.
Setup build(const RefinedMesh& m, const RasterOptions& o) {
  Setup s;
  const int nv = m.num_vertices(), nf = m.num_faces();
  const int threads = o.threads;
  const double sx = o.width / (o.view.x1 - o.view.x0), sy = o.height / (o.view.y1 - o.view.y0);

  // Which faces are drawn (finite positions and colours), triangle and
  // centroid numbering.
  std::vector<int> tri_start(nf + 1, 0), centroid_id(nf, -1);
  std::vector<std::uint8_t> vertex_ok(nv);
  for_range(threads, size_t(nv), size_t{4096}, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      const auto& c = m.colors[v];
      vertex_ok[v] = finite(m.positions[v]) && std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]);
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
    if (count > 0 && face_uses_centroid(m.face_offsets[f + 1] - m.face_offsets[f])) centroid_id[f] = nv + extra++;
    tri_start[f + 1] = tri_start[f] + count;
  }
  s.pix.resize(nv + extra);
  s.color.resize(nv + extra);
  for_range(threads, size_t(nv), size_t{4096}, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      const Vec2 p = m.positions[v];
      s.pix[v] = {(p.x - o.view.x0) * sx, (p.y - o.view.y0) * sy};
      for (int k = 0; k < 3; ++k) s.color[v][k] = static_cast<float>(m.colors[v][k]);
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
      if (face_uses_centroid(n)) {  // centroid: average position and working-space colour
        double x = 0, y = 0, c[3] = {0, 0, 0};
        for (int k = 0; k < n; ++k) {
          x += m.positions[fv[k]].x, y += m.positions[fv[k]].y;
          for (int j = 0; j < 3; ++j) c[j] += m.colors[fv[k]][j];
        }
        const int id = centroid_id[f];
        s.pix[id] = {(x / n - o.view.x0) * sx, (y / n - o.view.y0) * sy};
        for (int j = 0; j < 3; ++j) s.color[id][j] = static_cast<float>(c[j] / n);
      }
      for (int t = 0; t < face_triangle_count(n); ++t) {
        int slots[3];
        face_triangle_corners(n, t, slots);
        Tri& tri = s.tris[tri_start[f] + t];
        for (int k = 0; k < 3; ++k) tri.v[k] = slots[k] < 0 ? centroid_id[f] : fv[slots[k]];
        tri.face = static_cast<int>(f);
        const double a2 = cross(s.pix[tri.v[1]] - s.pix[tri.v[0]], s.pix[tri.v[2]] - s.pix[tri.v[0]]);
        s.flags[tri_start[f] + t] = a2 > 0 ? kPositive : a2 < 0 ? kNegative : 0;
      }
    }
  });

  // Orientation of each triangle (kPositive / kNegative flags, set above);
  // the minority sign (and zero) is "folded".
  long long balance = 0;
  for (std::uint8_t g : s.flags) balance += (g & kPositive) ? 1 : (g & kNegative) ? -1 : 0;
  const std::uint8_t majority = balance >= 0 ? kPositive : kNegative;
  for (int t = 0; t < ntri; ++t)
    if (!(s.flags[t] & majority)) s.flags[t] |= kFolded;

  // Boundary edges: directed edges a->b of drawn faces whose count exceeds
  // that of b->a (found through a CSR of each vertex's outgoing edges).
  std::vector<int> out_start(nv + 1, 0);
  for (int f = 0; f < nf; ++f) {
    if (tri_start[f + 1] == tri_start[f]) continue;
    for (int k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) ++out_start[m.face_vertices[k] + 1];
  }
  for (int v = 0; v < nv; ++v) out_start[v + 1] += out_start[v];
  std::vector<int> out_to(out_start[nv]);
  {
    std::vector<int> cursor(out_start.begin(), out_start.end() - 1);
    for (int f = 0; f < nf; ++f) {
      if (tri_start[f + 1] == tri_start[f]) continue;
      const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
      for (int k = 0; k < n; ++k) out_to[cursor[m.face_vertices[b + k]]++] = m.face_vertices[b + (k + 1) % n];
    }
  }
  // Per face edge a->b: net multiplicity #(a->b) - #(b->a).
  std::vector<std::vector<Segment>> chunk_segments;
  const size_t chunk = 16384;
  chunk_segments.resize((nf + chunk - 1) / chunk);
  for_range(threads, chunk_segments.size(), size_t{1}, [&](size_t cb, size_t ce) {
    for (size_t c = cb; c < ce; ++c) {
      const int f1 = static_cast<int>(std::min<size_t>(nf, (c + 1) * chunk));
      for (int f = static_cast<int>(c * chunk); f < f1; ++f) {
        if (tri_start[f + 1] == tri_start[f]) continue;
        const int b = m.face_offsets[f], n = m.face_offsets[f + 1] - b;
        for (int k = 0; k < n; ++k) {
          const int va = m.face_vertices[b + k], vb = m.face_vertices[b + (k + 1) % n];
          int ab = 0, ba = 0;
          for (int j = out_start[va]; j < out_start[va + 1]; ++j) ab += out_to[j] == vb;
          for (int j = out_start[vb]; j < out_start[vb + 1]; ++j) ba += out_to[j] == va;
          if (ab == ba) continue;
          s.flags[tri_start[f] + face_edge_triangle(n, k)] |= kBoundary;
          if (ab > ba)  // each of the ab copies carries its share of the net count
            chunk_segments[c].push_back({s.pix[va], s.pix[vb], static_cast<double>(ab - ba) / ab});
        }
      }
    }
  });
  for (auto& cs : chunk_segments) s.segments.insert(s.segments.end(), cs.begin(), cs.end());
  return s;
}

// ---- phase 2: coverage --------------------------------------------------------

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
      const double m = 0.5 * (xa + xb) - c0;
      row[c0] += dy * (1 - m);
      row[c0 + 1] += dy * m;
      continue;
    }
    // Split at integer x; within [xl, xr] the segment is linear in x.
    const double dydx = dy / (xr - xl);  // signed dy per unit x
    for (int c = c0; c <= c1; ++c) {
      const double cl = std::max(xl, static_cast<double>(c)), cr = std::min(xr, static_cast<double>(c + 1));
      if (!(cl < cr)) continue;
      const double piece = (cr - cl) * dydx;
      const double m = 0.5 * (cl + cr) - c;
      row[c] += piece * (1 - m);
      row[c + 1] += piece * m;
    }
  }
}

// Splits at x = 0 and x = W so that clamping x projects the outside parts
// onto the image's side lines (which preserves the winding inside).
template <class Fn>
void split_x(const Segment& s, int width, const Fn& fn) {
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

std::vector<float> coverage(const Setup& s, const RasterOptions& o) {
  const int W = o.width, H = o.height, T = o.tile_size;
  const int bands = (H + T - 1) / T;
  std::vector<float> alpha(static_cast<size_t>(W) * H, 0.0f);
  // Bin segment indices to bands (ascending, so accumulation order is fixed).
  std::vector<std::vector<int>> band_segments(bands);
  for (size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& g = s.segments[i];
    if (!finite(g.a) || !finite(g.b) || g.a.y == g.b.y) continue;
    const double ylo = std::min(g.a.y, g.b.y), yhi = std::max(g.a.y, g.b.y);
    if (yhi <= 0 || ylo >= H) continue;
    const int b0 = floor_clamped(ylo, 0, H - 1) / T;
    const int b1 = floor_clamped(yhi, 0, H - 1) / T;
    for (int b = b0; b <= b1; ++b) band_segments[b].push_back(static_cast<int>(i));
  }
  for_range(o.threads, size_t(bands), size_t{1}, [&](size_t bb, size_t be) {
    const int stride = W + 2;
    std::vector<double> acc;
    for (size_t band = bb; band < be; ++band) {
      const int r0 = static_cast<int>(band) * T, r1 = std::min(H, r0 + T);
      acc.assign(static_cast<size_t>(r1 - r0) * stride, 0.0);
      for (int i : band_segments[band])
        split_x(s.segments[i], W, [&](Vec2 p, Vec2 q) {
          accumulate(p, q, s.segments[i].weight, r0, r1, W, acc.data(), stride);
        });
      for (int r = r0; r < r1; ++r) {
        const double* row = acc.data() + static_cast<size_t>(r - r0) * stride;
        float* out = alpha.data() + static_cast<size_t>(r) * W;
        double sum = 0;
        for (int c = 0; c < W; ++c) {
          sum += row[c];
          double a = std::fabs(sum);
          a = a >= 1 - kCoverageSnap ? 1.0 : a <= kCoverageSnap ? 0.0 : a;
          out[c] = static_cast<float>(a);
        }
      }
    }
  });
  return alpha;
}

// ---- phase 3: colour ----------------------------------------------------------

struct Bins {
  int tiles_x = 0, tiles_y = 0;
  std::vector<int> start;  // CSR over tiles
  std::vector<int> tris;
};

// Tile range of triangle t (pixel squares touched by its bounding box);
// false when it misses the image.
bool tile_range(const Setup& s, const Tri& t, int W, int H, int shift, int r[4]) {
  const Vec2 a = s.pix[t.v[0]], b = s.pix[t.v[1]], c = s.pix[t.v[2]];
  const double x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
  const double y0 = std::min({a.y, b.y, c.y}), y1 = std::max({a.y, b.y, c.y});
  if (!(x1 >= 0 && y1 >= 0 && x0 < W && y0 < H)) return false;  // also NaN
  r[0] = floor_clamped(x0, 0, W - 1) >> shift;
  r[1] = floor_clamped(x1, 0, W - 1) >> shift;
  r[2] = floor_clamped(y0, 0, H - 1) >> shift;
  r[3] = floor_clamped(y1, 0, H - 1) >> shift;
  return true;
}

Bins bin_triangles(const Setup& s, const RasterOptions& o) {
  Bins bins;
  const int W = o.width, H = o.height, T = o.tile_size;
  bins.tiles_x = (W + T - 1) / T, bins.tiles_y = (H + T - 1) / T;
  const int shift = log2_int(T);
  const size_t ntiles = static_cast<size_t>(bins.tiles_x) * bins.tiles_y;
  const size_t ntri = s.tris.size();
  const size_t nchunks = std::max<size_t>(1, std::min<size_t>(64, (ntri + 16383) / 16384));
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
  return bins;
}

// Edge function of the directed edge (i -> j) at p, evaluated canonically from
// the lower vertex index so that the two triangles sharing an edge see exactly
// opposite values (no gaps, no cracks).
struct Edge {
  double a, b, c;  // value = a * x + b * y + c
};
// `sign` (+1 or -1) is applied on top (exact negation); written without
// data-dependent branches (the flips are unpredictable).
inline Edge make_edge(Vec2 pi, Vec2 pj, int i, int j, double sign) {
  const bool flip = j < i;
  const Vec2 p = flip ? pj : pi, q = flip ? pi : pj;
  Edge e{-(q.y - p.y), q.x - p.x, 0};
  e.c = -(e.a * p.x + e.b * p.y);
  const double m = flip ? -sign : sign;
  e.a *= m, e.b *= m, e.c *= m;
  return e;
}

// Final pass of a tile: sRGB colour and coverage alpha, or (0,0,0,0) where
// the pixel is not covered or no colour was found.
template <ColorSpace S>
void write_tile(const SrgbEncoder& enc, const std::vector<float>& alpha, const std::vector<int>& owner,
                const std::vector<float>& col, int W, int tx0, int ty0, int tw, int th, Image& img) {
  float srgb[3 * 1024];  // one tile row (tile_size <= 1024)
  for (int r = 0; r < th; ++r) {
    float* out = img.pixel(tx0, ty0 + r);
    const float* al = alpha.data() + static_cast<size_t>(ty0 + r) * W + tx0;
    const int* own = owner.data() + static_cast<size_t>(r) * tw;
    const float* cl = col.data() + 3 * static_cast<size_t>(r) * tw;
    enc.encode_n<S>(cl, srgb, tw);  // whole row (uncovered entries are discarded)
    for (int cx = 0; cx < tw; ++cx, out += 4) {
      if (!(al[cx] > 0) || own[cx] < 0) {
        out[0] = out[1] = out[2] = out[3] = 0.0f;
        continue;
      }
      out[0] = srgb[3 * cx], out[1] = srgb[3 * cx + 1], out[2] = srgb[3 * cx + 2];
      out[3] = al[cx];
    }
  }
}

void shade_tile(const Setup& s, const Bins& bins, const std::vector<float>& alpha, const SrgbEncoder& enc,
                const RasterOptions& o, int tile, Image& img, std::vector<int>& owner, std::vector<float>& col,
                std::vector<double>& best) {
  const int W = o.width, H = o.height, T = o.tile_size;
  const int tx0 = (tile % bins.tiles_x) * T, ty0 = (tile / bins.tiles_x) * T;
  const int tw = std::min(T, W - tx0), th = std::min(T, H - ty0);
  owner.assign(static_cast<size_t>(tw) * th, -1);
  col.resize(static_cast<size_t>(tw) * th * 3);
  const int* list = bins.tris.data() + bins.start[tile];
  const int count = bins.start[tile + 1] - bins.start[tile];

  for (int li = 0; li < count; ++li) {
    const int ti = list[li];
    const Tri& t = s.tris[ti];
    const Vec2 a = s.pix[t.v[0]], b = s.pix[t.v[1]], c = s.pix[t.v[2]];
    // Pixel centres (col + 1/2, row + 1/2) inside the bounding box and tile.
    const double minx = std::min({a.x, b.x, c.x}), maxx = std::max({a.x, b.x, c.x});
    const double miny = std::min({a.y, b.y, c.y}), maxy = std::max({a.y, b.y, c.y});
    const int c0 = ceil_clamped(minx - 0.5, tx0, tx0 + tw), c1 = floor_clamped(maxx - 0.5, tx0 - 1, tx0 + tw - 1);
    const int r0 = ceil_clamped(miny - 0.5, ty0, ty0 + th), r1 = floor_clamped(maxy - 0.5, ty0 - 1, ty0 + th - 1);
    if (c0 > c1 || r0 > r1) continue;
    const double area2 = cross(b - a, c - a);
    if (!(area2 != 0)) continue;
    // e0: edge b->c (weight of a), e1: c->a (weight of b), e2: a->b (weight of c),
    // negated for clockwise triangles (exact, so shared edges stay consistent).
    const double sg = area2 < 0 ? -1.0 : 1.0;
    const Edge e0 = make_edge(b, c, t.v[1], t.v[2], sg), e1 = make_edge(c, a, t.v[2], t.v[0], sg),
               e2 = make_edge(a, b, t.v[0], t.v[1], sg);
    const float* ca = s.color[t.v[0]].data();
    const float* cb = s.color[t.v[1]].data();
    const float* cc = s.color[t.v[2]].data();
    for (int r = r0; r <= r1; ++r) {
      const double y = r + 0.5;
      const double b0 = e0.b * y + e0.c, b1 = e1.b * y + e1.c, b2 = e2.b * y + e2.c;
      for (int cx = c0; cx <= c1; ++cx) {
        const double x = cx + 0.5;
        const double w0 = e0.a * x + b0, w1 = e1.a * x + b1, w2 = e2.a * x + b2;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double sum = w0 + w1 + w2;
        if (!(sum > 0)) continue;
        const double inv = 1.0 / sum;
        const float l0 = static_cast<float>(w0 * inv), l1 = static_cast<float>(w1 * inv),
                    l2 = static_cast<float>(w2 * inv);
        const size_t i = static_cast<size_t>(r - ty0) * tw + (cx - tx0);
        owner[i] = ti;
        for (int k = 0; k < 3; ++k) col[3 * i + k] = l0 * ca[k] + l1 * cb[k] + l2 * cc[k];
      }
    }
  }

  // Partially covered pixels whose centre no triangle contains.
  int missing = 0;
  for (int r = 0; r < th; ++r)
    for (int cx = 0; cx < tw; ++cx)
      if (owner[static_cast<size_t>(r) * tw + cx] < 0 && alpha[static_cast<size_t>(ty0 + r) * W + tx0 + cx] > 0)
        ++missing;
  if (missing > 0) {
    best.assign(static_cast<size_t>(tw) * th, kInf);
    // Pass 0: boundary and folded triangles, near the pixel (the nearest
    // covered point is within half a pixel diagonal of the centre). Pass 1
    // (rare, numerical corner cases): every triangle of the tile.
    for (int pass = 0; pass < 2 && missing > 0; ++pass) {
      for (int li = 0; li < count; ++li) {
        const int ti = list[li];
        if (pass == 0 && !(s.flags[ti] & (kBoundary | kFolded))) continue;
        const Tri& t = s.tris[ti];
        const Vec2 a = s.pix[t.v[0]], b = s.pix[t.v[1]], c = s.pix[t.v[2]];
        const double reach = pass == 0 ? 0.7072 : kInf;
        const double minx = std::min({a.x, b.x, c.x}) - reach, maxx = std::max({a.x, b.x, c.x}) + reach;
        const double miny = std::min({a.y, b.y, c.y}) - reach, maxy = std::max({a.y, b.y, c.y}) + reach;
        const int c0 = ceil_clamped(minx - 0.5, tx0, tx0 + tw), c1 = floor_clamped(maxx - 0.5, tx0 - 1, tx0 + tw - 1);
        const int r0 = ceil_clamped(miny - 0.5, ty0, ty0 + th), r1 = floor_clamped(maxy - 0.5, ty0 - 1, ty0 + th - 1);
        for (int r = r0; r <= r1; ++r)
          for (int cx = c0; cx <= c1; ++cx) {
            const size_t i = static_cast<size_t>(r - ty0) * tw + (cx - tx0);
            if (owner[i] >= 0 || !(alpha[static_cast<size_t>(r) * W + cx] > 0)) continue;
            double w[3];
            const double d = closest_point_on_triangle({cx + 0.5, r + 0.5}, a, b, c, w);
            if (!(d < best[i])) continue;
            best[i] = d;
            for (int k = 0; k < 3; ++k)
              col[3 * i + k] = static_cast<float>(w[0] * s.color[t.v[0]][k] + w[1] * s.color[t.v[1]][k] +
                                                  w[2] * s.color[t.v[2]][k]);
          }
      }
      missing = 0;
      for (size_t i = 0; i < best.size(); ++i)
        if (owner[i] < 0 && best[i] == kInf &&
            alpha[static_cast<size_t>(ty0 + i / tw) * W + tx0 + i % tw] > 0)
          ++missing;
    }
    for (size_t i = 0; i < best.size(); ++i)
      if (owner[i] < 0 && best[i] < kInf) owner[i] = std::numeric_limits<int>::max();  // coloured by nearest
  }

  switch (enc.space()) {
    case ColorSpace::SRGB: return write_tile<ColorSpace::SRGB>(enc, alpha, owner, col, W, tx0, ty0, tw, th, img);
    case ColorSpace::Linear: return write_tile<ColorSpace::Linear>(enc, alpha, owner, col, W, tx0, ty0, tw, th, img);
    case ColorSpace::Lab: return write_tile<ColorSpace::Lab>(enc, alpha, owner, col, W, tx0, ty0, tw, th, img);
  }
}

Image rasterize_impl(const RefinedMesh& mesh, const RasterOptions& o) {
  const Setup s = build(mesh, o);
  const std::vector<float> alpha = coverage(s, o);
  const Bins bins = bin_triangles(s, o);
  const SrgbEncoder enc(mesh.space);
  Image img(o.width, o.height);
  const size_t ntiles = static_cast<size_t>(bins.tiles_x) * bins.tiles_y;
  for_range(o.threads, ntiles, size_t{1}, [&](size_t b, size_t e) {
    std::vector<int> owner;
    std::vector<float> col;
    std::vector<double> best;
    for (size_t t = b; t < e; ++t) shade_tile(s, bins, alpha, enc, o, static_cast<int>(t), img, owner, col, best);
  });
  return img;
}

}  // namespace

Image rasterize(const RefinedMesh& mesh, const RasterOptions& options) {
  validate_view(options.view);
  validate_size(options.width, options.height);
  if (options.tile_size < 8 || options.tile_size > 1024 || (options.tile_size & (options.tile_size - 1)) != 0)
    throw ArgumentError("rasterize: tile size " + std::to_string(options.tile_size) +
                        " must be a power of two in 8..1024");
  check_threads(options.threads, "rasterize");
  check_mesh(mesh);
  return with_threads(options.threads, [&] { return rasterize_impl(mesh, options); });
}

}  // namespace surf2d
