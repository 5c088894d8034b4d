// The rasteriser's channel phase on top of detail/raster_geometry.h: per
// tile, triangles binned to the tile (ascending index) are scan-converted at
// pixel centres (later triangles overwrite earlier ones), and partially
// covered pixels whose centre is outside the mesh take the values of the
// nearest point of a boundary (or folded) triangle. A tile's values then go
// to a sink: float channels + coverage (rasterize_channels) or sRGB + alpha
// (rasterize). The kernels are instantiated for 1..4 channels known at
// compile time (0: any count, read at run time).
#include "gradmesh/rasterize.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/progress.h"
#include "gradmesh/detail/raster_geometry.h"
#include "gradmesh/detail/srgb_encoder.h"

namespace surf2d {
namespace {

using detail::ceil_clamped;
using detail::floor_clamped;
using detail::kBoundary;
using detail::kFolded;
using detail::RasterBins;
using detail::RasterGeometry;
using detail::RasterTri;

constexpr double kInf = std::numeric_limits<double>::infinity();

// C > 0: compile-time channel count; C == 0: run-time count `n`.
template <int C>
struct Channels {
  static constexpr int get(int) { return C; }
};
template <>
struct Channels<0> {
  static int get(int n) { return n; }
};

// Per-vertex values as floats (vertices, then the n-gon centroids as the
// double average of their face's values).
template <int C>
std::vector<float> vertex_values(const RasterMesh& m, const RasterGeometry& g, const RasterOptions& o) {
  const int n = Channels<C>::get(m.channels);
  const int st = m.stride > 0 ? m.stride : m.channels;
  const int nv = g.num_vertices;
  std::vector<float> vals(g.pix.size() * n);
  detail::raster_for(o.serial, nv, 4096, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      const double* x = m.values + v * st;
      for (int k = 0; k < n; ++k) vals[v * n + k] = static_cast<float>(x[k]);
    }
  });
  detail::raster_for(o.serial, g.centroid_face.size(), 2048, [&](size_t b, size_t e) {
    std::vector<double> sum(n);
    for (size_t i = b; i < e; ++i) {
      const int f = g.centroid_face[i];
      const int fb = m.face_offsets[f], fn = m.face_offsets[f + 1] - fb;
      std::fill(sum.begin(), sum.end(), 0.0);
      for (int k = 0; k < fn; ++k) {
        const double* x = m.values + static_cast<size_t>(m.face_vertices[fb + k]) * st;
        for (int j = 0; j < n; ++j) sum[j] += x[j];
      }
      float* out = vals.data() + (nv + i) * n;
      for (int j = 0; j < n; ++j) out[j] = static_cast<float>(sum[j] / fn);
    }
  });
  return vals;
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

// Closest point of triangle (a, b, c) to p: barycentric weights (Ericson,
// Real-Time Collision Detection §5.1.5) and the squared distance.
double closest_on_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c, double w[3]) {
  const Vec2 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  auto finish = [&](double u, double v, double x) {  // weights of a, b, c
    w[0] = u, w[1] = v, w[2] = x;
    const Vec2 q = u * a + v * b + x * c;
    return dot(p - q, p - q);
  };
  if (d1 <= 0 && d2 <= 0) return finish(1, 0, 0);
  const Vec2 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return finish(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return finish(1 - v, v, 0);
  }
  const Vec2 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return finish(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double x = d2 / (d2 - d6);
    return finish(1 - x, 0, x);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double x = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return finish(0, 1 - x, x);
  }
  const double denom = va + vb + vc;
  if (!(denom != 0)) {  // degenerate triangle: nearest vertex
    double best = kInf, bw[3] = {1, 0, 0};
    const Vec2 vs[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const double d = dot(p - vs[k], p - vs[k]);
      if (d < best) best = d, bw[0] = k == 0, bw[1] = k == 1, bw[2] = k == 2;
    }
    return finish(bw[0], bw[1], bw[2]);
  }
  const double v = vb / denom, x = vc / denom;
  return finish(1 - v - x, v, x);
}

// One tile's interpolated values: owner[i] >= 0 where pixel i got values
// (the triangle whose interior holds its centre, or INT_MAX when coloured by
// the nearest point), val[i * n ..] its n values.
struct TileValues {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<int> owner;
  std::vector<float> val;
  std::vector<double> best;
};

template <int C>
void shade_tile(const RasterGeometry& s, const std::vector<float>& vals, int n_rt, const RasterBins& bins,
                const std::vector<float>& alpha, const RasterOptions& o, int tile, TileValues& tv) {
  const int n = Channels<C>::get(n_rt);
  const int W = o.width, H = o.height, T = o.tile_size;
  const int tx0 = (tile % bins.tiles_x) * T, ty0 = (tile / bins.tiles_x) * T;
  const int tw = std::min(T, W - tx0), th = std::min(T, H - ty0);
  tv.x0 = tx0, tv.y0 = ty0, tv.w = tw, tv.h = th;
  std::vector<int>& owner = tv.owner;
  std::vector<float>& col = tv.val;
  owner.assign(static_cast<size_t>(tw) * th, -1);
  col.resize(static_cast<size_t>(tw) * th * n);
  const int* list = bins.tris.data() + bins.start[tile];
  const int count = bins.start[tile + 1] - bins.start[tile];

  for (int li = 0; li < count; ++li) {
    const int ti = list[li];
    const RasterTri& t = s.tris[ti];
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
    const float* ca = vals.data() + static_cast<size_t>(t.v[0]) * n;
    const float* cb = vals.data() + static_cast<size_t>(t.v[1]) * n;
    const float* cc = vals.data() + static_cast<size_t>(t.v[2]) * n;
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
        for (int k = 0; k < n; ++k) col[n * i + k] = l0 * ca[k] + l1 * cb[k] + l2 * cc[k];
      }
    }
  }

  // Partially covered pixels whose centre no triangle contains.
  int missing = 0;
  for (int r = 0; r < th; ++r)
    for (int cx = 0; cx < tw; ++cx)
      if (owner[static_cast<size_t>(r) * tw + cx] < 0 && alpha[static_cast<size_t>(ty0 + r) * W + tx0 + cx] > 0)
        ++missing;
  if (missing == 0) return;
  std::vector<double>& best = tv.best;
  best.assign(static_cast<size_t>(tw) * th, kInf);
  // Pass 0: boundary and folded triangles, near the pixel (the nearest
  // covered point is within half a pixel diagonal of the centre). Pass 1
  // (rare, numerical corner cases): every triangle of the tile.
  for (int pass = 0; pass < 2 && missing > 0; ++pass) {
    for (int li = 0; li < count; ++li) {
      const int ti = list[li];
      if (pass == 0 && !(s.flags[ti] & (kBoundary | kFolded))) continue;
      const RasterTri& t = s.tris[ti];
      const Vec2 a = s.pix[t.v[0]], b = s.pix[t.v[1]], c = s.pix[t.v[2]];
      const double reach = pass == 0 ? 0.7072 : kInf;
      const double minx = std::min({a.x, b.x, c.x}) - reach, maxx = std::max({a.x, b.x, c.x}) + reach;
      const double miny = std::min({a.y, b.y, c.y}) - reach, maxy = std::max({a.y, b.y, c.y}) + reach;
      const int c0 = ceil_clamped(minx - 0.5, tx0, tx0 + tw), c1 = floor_clamped(maxx - 0.5, tx0 - 1, tx0 + tw - 1);
      const int r0 = ceil_clamped(miny - 0.5, ty0, ty0 + th), r1 = floor_clamped(maxy - 0.5, ty0 - 1, ty0 + th - 1);
      const float* va = vals.data() + static_cast<size_t>(t.v[0]) * n;
      const float* vb = vals.data() + static_cast<size_t>(t.v[1]) * n;
      const float* vc = vals.data() + static_cast<size_t>(t.v[2]) * n;
      for (int r = r0; r <= r1; ++r)
        for (int cx = c0; cx <= c1; ++cx) {
          const size_t i = static_cast<size_t>(r - ty0) * tw + (cx - tx0);
          if (owner[i] >= 0 || !(alpha[static_cast<size_t>(r) * W + cx] > 0)) continue;
          double w[3];
          const double d = closest_on_triangle({cx + 0.5, r + 0.5}, a, b, c, w);
          if (!(d < best[i])) continue;
          best[i] = d;
          for (int k = 0; k < n; ++k) col[n * i + k] = static_cast<float>(w[0] * va[k] + w[1] * vb[k] + w[2] * vc[k]);
        }
    }
    missing = 0;
    for (size_t i = 0; i < best.size(); ++i)
      if (owner[i] < 0 && best[i] == kInf && alpha[static_cast<size_t>(ty0 + i / tw) * W + tx0 + i % tw] > 0)
        ++missing;
  }
  for (size_t i = 0; i < best.size(); ++i)
    if (owner[i] < 0 && best[i] < kInf) owner[i] = std::numeric_limits<int>::max();  // coloured by nearest
}

// Runs the phases and hands each shaded tile to sink(tile_values).
template <int C, class Sink>
void rasterize_tiles(const RasterMesh& mesh, const RasterOptions& o, std::vector<float>& alpha, const Sink& sink) {
  const RasterGeometry s = detail::build_raster_geometry(mesh, o);
  const std::vector<float> vals = vertex_values<C>(mesh, s, o);
  alpha = detail::raster_coverage(s, o);
  const RasterBins bins = detail::bin_raster_triangles(s, o);
  const size_t ntiles = static_cast<size_t>(bins.tiles_x) * bins.tiles_y;
  ProgressStage progress("rasterising", static_cast<long long>(ntiles));  // (core/progress.h)
  detail::raster_for(o.serial, ntiles, 1, [&](size_t b, size_t e) {
    TileValues tv;
    for (size_t t = b; t < e; ++t) {
      shade_tile<C>(s, vals, mesh.channels, bins, alpha, o, static_cast<int>(t), tv);
      sink(tv);
    }
    progress.add(static_cast<long long>(e - b));
  });
}

// Colour sink: sRGB colour and coverage alpha, or (0,0,0,0) where the pixel
// is not covered or no colour was found.
template <ColorSpace S>
void write_colour_tile(const detail::SrgbEncoder& enc, const std::vector<float>& alpha, const TileValues& tv, int W,
                       Image& img) {
  float srgb[3 * 1024];  // one tile row (tile_size <= 1024)
  for (int r = 0; r < tv.h; ++r) {
    float* out = img.pixel(tv.x0, tv.y0 + r);
    const float* al = alpha.data() + static_cast<size_t>(tv.y0 + r) * W + tv.x0;
    const int* own = tv.owner.data() + static_cast<size_t>(r) * tv.w;
    const float* cl = tv.val.data() + 3 * static_cast<size_t>(r) * tv.w;
    enc.encode_n<S>(cl, srgb, tv.w);  // whole row (uncovered entries are discarded)
    for (int cx = 0; cx < tv.w; ++cx, out += 4) {
      if (!(al[cx] > 0) || own[cx] < 0) {
        out[0] = out[1] = out[2] = out[3] = 0.0f;
        continue;
      }
      out[0] = srgb[3 * cx], out[1] = srgb[3 * cx + 1], out[2] = srgb[3 * cx + 2];
      out[3] = al[cx];
    }
  }
}

template <int C>
void rasterize_channels_as(const RasterMesh& mesh, const RasterOptions& o, ChannelImage& img) {
  const int n = mesh.channels;
  img.values.assign(static_cast<size_t>(o.width) * o.height * n, 0.0f);
  rasterize_tiles<C>(mesh, o, img.coverage, [&](const TileValues& tv) {
    for (int r = 0; r < tv.h; ++r) {
      float* out = img.pixel(tv.x0, tv.y0 + r);
      float* cov = img.coverage.data() + static_cast<size_t>(tv.y0 + r) * o.width + tv.x0;
      const int* own = tv.owner.data() + static_cast<size_t>(r) * tv.w;
      const float* in = tv.val.data() + static_cast<size_t>(r) * tv.w * n;
      for (int cx = 0; cx < tv.w; ++cx, out += n, in += n) {
        if (!(cov[cx] > 0) || own[cx] < 0) {
          cov[cx] = 0.0f;  // no value found: not drawn (values stay 0)
          continue;
        }
        std::copy(in, in + Channels<C>::get(n), out);
      }
    }
  });
}

// Runs f() in a task arena of options.threads threads when asked.
template <class F>
void in_arena(const RasterOptions& o, const F& f) {
  if (o.threads > 0 && !o.serial) {
    tbb::task_arena arena(o.threads);
    arena.execute(f);
  } else {
    f();
  }
}

}  // namespace

RasterMesh raster_mesh(const RefinedMesh& m) {
  static_assert(sizeof(m.colors[0]) == 3 * sizeof(double), "colour triples must be packed");
  RasterMesh r;
  r.positions = m.positions;
  r.values = m.colors.empty() ? nullptr : m.colors.data()->data();
  r.channels = 3;
  r.stride = 3;
  r.face_offsets = m.face_offsets;
  r.face_vertices = m.face_vertices;
  return r;
}

ChannelImage rasterize_channels(const RasterMesh& mesh, const RasterOptions& options) {
  detail::check_raster_input(mesh, options);
  ChannelImage img;
  img.width = options.width, img.height = options.height, img.channels = mesh.channels;
  in_arena(options, [&] {
    switch (mesh.channels) {
      case 1: return rasterize_channels_as<1>(mesh, options, img);
      case 2: return rasterize_channels_as<2>(mesh, options, img);
      case 3: return rasterize_channels_as<3>(mesh, options, img);
      case 4: return rasterize_channels_as<4>(mesh, options, img);
      default: return rasterize_channels_as<0>(mesh, options, img);
    }
  });
  return img;
}

Image rasterize(const RasterMesh& mesh, ColorSpace space, const RasterOptions& options) {
  if (mesh.channels != 3)
    throw ArgumentError("rasterize: a colour image needs 3 channels per vertex, not " +
                        std::to_string(mesh.channels));
  detail::check_raster_input(mesh, options);
  Image img;
  in_arena(options, [&] {
    img = Image(options.width, options.height);
    const detail::SrgbEncoder enc(space);
    std::vector<float> alpha;
    rasterize_tiles<3>(mesh, options, alpha, [&](const TileValues& tv) {
      switch (space) {
        case ColorSpace::SRGB: return write_colour_tile<ColorSpace::SRGB>(enc, alpha, tv, options.width, img);
        case ColorSpace::Linear: return write_colour_tile<ColorSpace::Linear>(enc, alpha, tv, options.width, img);
        case ColorSpace::Lab: return write_colour_tile<ColorSpace::Lab>(enc, alpha, tv, options.width, img);
      }
    });
  });
  return img;
}

Image rasterize(const RefinedMesh& mesh, const RasterOptions& options) {
  if (mesh.colors.size() != mesh.positions.size())
    throw ArgumentError("rasterize: the refined mesh has " + std::to_string(mesh.positions.size()) +
                        " positions but " + std::to_string(mesh.colors.size()) + " colours");
  return rasterize(raster_mesh(mesh), mesh.space, options);
}

}  // namespace surf2d
