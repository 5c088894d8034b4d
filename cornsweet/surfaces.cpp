#include "cornsweet/surfaces.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "core/errors.h"
#include "core/parallel.h"

namespace surf2d::cornsweet {
namespace {

float sample(const Plane& pl, Vec2 p) { return sample_bilinear(pl, p.x, p.y); }

/// p(f) by table for one weight.
struct ProfileTable {
  static constexpr int kN = 1024;
  std::array<double, kN + 1> f, p;
  double w;
  explicit ProfileTable(double weight) : w(weight) {
    for (int k = 0; k <= kN; ++k) {
      const ProfilePoint q = profile(double(k) / kN, weight);
      f[k] = q.f;
      p[k] = q.p;
    }
  }
  double at(double x) const {
    if (x <= 0) return 1;
    if (x >= 1) return 0;
    const int k = static_cast<int>(std::upper_bound(f.begin(), f.end(), x) - f.begin());
    const int a = std::max(0, k - 1), b = std::min(kN, k);
    if (f[b] == f[a]) return p[a];
    const double t = (x - f[a]) / (f[b] - f[a]);
    return p[a] + t * (p[b] - p[a]);
  }
};

}  // namespace

ProfilePoint profile(double v, double w) {
  const double b0 = (1 - v) * (1 - v), b1 = 2 * v * (1 - v), b2 = v * v;
  const double den = b0 + w * b1 + b2;
  return {b2 / den, b0 / den};
}

double profile_at(double f, double w) {
  if (f <= 0) return 1;
  if (f >= 1) return 0;
  double lo = 0, hi = 1;  // f(v) is increasing in v for w > 0
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (profile(mid, w).f < f ? lo : hi) = mid;
  }
  return profile(0.5 * (lo + hi), w).p;
}

Signs decide_signs(const std::vector<FittedCurve>& curves, const Plane& L, const SurfaceOptions& o, int threads) {
  Signs signs(curves.size());
  const double band = std::max(1.0, o.sign_band);
  for_each_index(threads, curves.size(), std::size_t{1}, [&](std::size_t c) {
    const offset::Curve& cv = curves[c].curve;
    const auto fr = offset::frames(cv);
    const int n = static_cast<int>(cv.points.size());
    for (int s = 0; s < 2; ++s) signs[c][s].assign(n, 1);
    for (int i = 0; i < n; ++i) {
      const Vec2 nrm = fr[i].normal;
      const Vec2 t = fr[i].tangent;
      double sum[2] = {0, 0};
      int cnt = 0;
      for (double d = 1.5; d <= 1.5 + band; d += 1)
        for (double lat = -1; lat <= 1; lat += 1) {
          const Vec2 base = cv.points[i] + lat * t;
          sum[0] += sample(L, base + d * nrm);
          sum[1] += sample(L, base - d * nrm);
          ++cnt;
        }
      const int left = sum[0] >= sum[1] ? 1 : -1;
      signs[c][0][i] = left;
      signs[c][1][i] = -left;
    }
  });
  return signs;
}

offset::Drawing make_drawing(const std::vector<FittedCurve>& curves, const Signs& signs, int width, int height,
                             const SurfaceOptions& o) {
  offset::Drawing d;
  d.profile = offset::Profile::Cornsweet;
  const double margin = border_margin(o, width, height);
  d.domain = {-margin, -margin, width + margin, height + margin};
  d.source = "edges";
  for (std::size_t c = 0; c < curves.size(); ++c) {
    offset::DrawingCurve dc;
    dc.curve = curves[c].curve;
    // fitting moves control points along the normal onto the chain, which can
    // put them just outside the photo: they stay a quarter pixel inside it
    // (the border tests, and the extensions beyond it, start there)
    for (Vec2& p : dc.curve.points) p = on_photo(p, width, height);
    dc.name = "edge" + std::to_string(curves[c].chain);
    dc.ends = offset::EndStyle::Sharp;
    const std::size_t n = dc.curve.points.size();
    for (int s = 0; s < 2; ++s) {
      dc.attributes[s].resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        offset::SideAttributes& a = dc.attributes[s][i];
        a.extent = o.extent;
        a.height = signs[c][s][i];
        a.weight = o.weight;
      }
    }
    d.curves.push_back(std::move(dc));
  }
  // Ends that leave the photo go on beyond its border; other free ends fade
  // (extent and height 0 there, Fig. 4.20), except those on the border (the
  // edge goes on beyond the frame) and those at junctions (offset/'s
  // junction rule decides those).
  const std::vector<std::uint8_t> extended = extend_border_ends(d, curves, width, height);
  for (std::size_t c = 0; c < d.curves.size(); ++c) {
    offset::DrawingCurve& dc = d.curves[c];
    if (dc.curve.closed) continue;
    const std::size_t n = dc.curve.points.size();
    for (int k = 0; k < 2; ++k) {
      const std::size_t end = k == 0 ? 0 : n - 1;
      if (extended[2 * c + k] || curves[c].junction[k] || on_photo_border(dc.curve.points[end], width, height))
        continue;
      for (int s = 0; s < 2; ++s) dc.attributes[s][end].extent = dc.attributes[s][end].height = 0;
    }
  }
  return d;
}

offset::OffsetResult control_meshes(const offset::Drawing& drawing, const SurfaceOptions& o, int threads) {
  offset::OffsetOptions oo;
  oo.solution = offset::Solution::Rays;
  oo.threshold = o.threshold_extent;
  oo.max_angle = 180;  // no high-curvature columns: corners are tagged instead
  oo.threads = threads;
  return offset::make_control_meshes(drawing, oo);
}

Headroom headroom(const LinearImage& im, bool image_range, int threads) {
  const int W = im.width, H = im.height;
  Plane up(W, H), down(W, H);
  const double ymax = image_range ? im.y_max : 100.0, ymin = image_range ? im.y_min : 0.0;
  const float top = static_cast<float>(std::log10(1.0 + ymax)), bottom = static_cast<float>(std::log10(1.0 + ymin));
  for_range(threads, up.v.size(), std::size_t{16384}, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i != e; ++i) {
      const float l = im.L.v[i];
      const float cap = std::log10(1.0f + std::min(static_cast<float>(ymax), im.y_cap.v[i]));
      const float floor = std::log10(1.0f + std::max(static_cast<float>(ymin), im.y_floor.v[i]));
      up.v[i] = std::max(0.0f, std::min(top, cap) - l);
      down.v[i] = std::max(0.0f, l - std::max(bottom, floor));
    }
  });
  // 3 x 3 minimum, separably (rows, then columns)
  auto erode = [&](const Plane& in) {
    Plane rowmin(W, H), out(W, H);
    for_each_index(threads, H, 1, [&](int y) {
      for (int x = 0; x < W; ++x) {
        float m = in.at(x, y);
        if (x > 0) m = std::min(m, in.at(x - 1, y));
        if (x + 1 < W) m = std::min(m, in.at(x + 1, y));
        rowmin.at(x, y) = m;
      }
    });
    for_each_index(threads, H, 1, [&](int y) {
      for (int x = 0; x < W; ++x) {
        float m = rowmin.at(x, y);
        if (y > 0) m = std::min(m, rowmin.at(x, y - 1));
        if (y + 1 < H) m = std::min(m, rowmin.at(x, y + 1));
        out.at(x, y) = m;
      }
    });
    return out;
  };
  Headroom h;
  h.up = erode(up);
  h.down = erode(down);
  h.up_pixel = std::move(up);
  h.down_pixel = std::move(down);
  return h;
}

void threshold_heights(std::vector<double>& z, double t, bool closed) {
  const int n = static_cast<int>(z.size());
  if (n < 2 || !(t >= 0)) return;
  std::vector<double> u(n), U(n), L(n);
  for (int i = 0; i < n; ++i) u[i] = std::pow(10.0, z[i]) - 1.0;
  U = u;
  L = u;
  const int rounds = closed ? 2 : 1;  // a loop: go round twice so every distance is seen
  for (int r = 0; r < rounds; ++r) {
    for (int k = 1; k < n + (closed ? n : 0); ++k) {
      const int i = k % n, j = (k - 1) % n;
      U[i] = std::min(U[i], U[j] + t);
      L[i] = std::max(L[i], L[j] - t);
    }
    for (int k = n - 2 + (closed ? n : 0); k >= 0; --k) {
      const int i = k % n, j = (k + 1) % n;
      U[i] = std::min(U[i], U[j] + t);
      L[i] = std::max(L[i], L[j] - t);
    }
  }
  for (int i = 0; i < n; ++i) {
    double v = 0;
    if (u[i] > 0) v = std::max(0.0, U[i]);
    else if (u[i] < 0) v = std::min(0.0, L[i]);
    z[i] = std::log10(1.0 + v);
  }
}

std::vector<CornsweetSurface> make_surfaces(const offset::OffsetResult& meshes, const Plane& T, const Headroom& room,
                                            const SurfaceOptions& o, int threads) {
  if (!(o.lambda >= 0)) throw ArgumentError("cornsweet: lambda must be >= 0");
  std::vector<CornsweetSurface> out(meshes.layouts.size());
  const double base_height = std::log10(1.0 + o.lambda);
  for_each_index(threads, out.size(), std::size_t{1}, [&](std::size_t m) {
    const offset::MeshLayout& layout = meshes.layouts[m];
    CornsweetSurface& s = out[m];
    s.columns = layout.columns;
    s.closed = layout.closed;
    const std::size_t n = s.columns.size();
    s.z.assign(n, 0);
    s.weight.assign(n, o.weight);
    s.texture.assign(n, 1);
    s.bound.assign(n, HUGE_VAL);
    std::unique_ptr<ProfileTable> table;  // of the last weight seen (usually the only one)
    for (std::size_t i = 0; i < n; ++i) {
      const offset::MeshColumn& c = s.columns[i];
      s.weight[i] = c.attributes.weight;
      const Vec2 ray = c.outer - c.base;
      const double len = norm(ray);
      if (!(len > 1e-9) || c.height == 0) continue;  // zero extent or zeroed at a junction / end
      const Vec2 dir = (1.0 / len) * ray;
      const int sign = c.height > 0 ? 1 : -1;
      double tex = 1;
      if (o.use_textureness && !T.empty()) {
        const double reach = std::max(1.0, o.neighbourhood * len);
        double sum = 0;
        int cnt = 0;
        for (double d = 1; d <= reach + 1e-9; d += 1) {
          sum += sample(T, c.base + d * dir);
          ++cnt;
        }
        tex = cnt > 0 ? sum / cnt : 1;
      }
      s.texture[i] = tex;
      double z = base_height * tex;
      if (o.avoid_clipping) {
        if (!table || table->w != s.weight[i]) table = std::make_unique<ProfileTable>(s.weight[i]);
        const Plane& r = sign > 0 ? room.up : room.down;
        double bound = HUGE_VAL;
        for (double d = 0.5; d <= len; d = d < 4 ? d + 0.5 : d + 1) {
          const double p = table->at(d / len);
          if (p <= 1e-6) break;
          bound = std::min(bound, sample(r, c.base + d * dir) / p);
        }
        s.bound[i] = bound;
        z = std::min(z, bound);
      }
      s.z[i] = sign * z;
    }
    s.z_raw = s.z;
    threshold_heights(s.z, o.threshold_height, s.closed);
  });
  return out;
}

std::vector<SurfacePiece> surface_pieces(const CornsweetSurface& s) {
  const int n = static_cast<int>(s.columns.size());
  std::vector<SurfacePiece> out;
  if (n < 2) return out;
  std::vector<int> tags;
  for (int i = 0; i < n; ++i)
    if (s.columns[i].tagged && !s.columns[i].extra) tags.push_back(i);
  if (!s.closed) {
    if (tags.empty() || tags.front() != 0) tags.insert(tags.begin(), 0);
    if (tags.back() != n - 1) tags.push_back(n - 1);
    for (std::size_t k = 0; k + 1 < tags.size(); ++k) out.push_back({tags[k], tags[k + 1] - tags[k] + 1, false});
    return out;
  }
  if (tags.empty()) {
    if (n >= 3) out.push_back({0, n, true});
    else out.push_back({0, n, false});
    return out;
  }
  for (std::size_t k = 0; k < tags.size(); ++k) {
    const int a = tags[k], b = tags[(k + 1) % tags.size()];
    int count = (b - a + n) % n + 1;
    if (tags.size() == 1) count = n + 1;  // one tag: a piece from it all the way round to it
    out.push_back({a, count, false});
  }
  return out;
}

namespace {

/// The blended column quantities at parameter u of a piece: A = sum N Q,
/// B = sum N w Q, C = sum N O, W = sum N w, H = sum N z.
struct Blend {
  Vec2 A, B, C;
  double W = 0, H = 0;
};

Blend blend(const CornsweetSurface& s, const SurfacePiece& pc, double u) {
  const int n = static_cast<int>(s.columns.size());
  auto col = [&](int k) { return (pc.first + k) % n; };
  Blend b;
  auto add = [&](int k, double N) {
    const int i = col(k);
    const offset::MeshColumn& c = s.columns[i];
    b.A = b.A + N * c.base;
    b.B = b.B + (N * s.weight[i]) * c.base;
    b.C = b.C + N * c.outer;
    b.W += N * s.weight[i];
    b.H += N * s.z[i];
  };
  u = std::clamp(u, 0.0, 1.0);
  if (pc.periodic) {
    const int m = pc.count;
    const double x = u * m;
    int seg = std::min(static_cast<int>(x), m - 1);
    const double t = x - seg, t2 = t * t, t3 = t2 * t;
    const double N[4] = {(1 - 3 * t + 3 * t2 - t3) / 6, (3 * t3 - 6 * t2 + 4) / 6, (-3 * t3 + 3 * t2 + 3 * t + 1) / 6,
                         t3 / 6};
    // uniform periodic: at u = i / m the curve point belongs to control point
    // i (the Greville abscissa), so segment seg blends points seg-1 .. seg+2
    for (int k = 0; k < 4; ++k) add(((seg - 1 + k) % m + m) % m, N[k]);
    return b;
  }
  const int cnt = pc.count;
  const int p = std::min(3, cnt - 1);
  if (p <= 0) {
    add(0, 1);
    return b;
  }
  // clamped uniform knots: p+1 zeros, 1 .. cnt-p-1, p+1 copies of cnt-p
  const int spans = cnt - p;
  auto knot = [&](int i) -> double {
    if (i <= p) return 0;
    if (i >= cnt) return spans;
    return i - p;
  };
  const double x = u * spans;
  int span = std::min(p + static_cast<int>(x), cnt - 1);  // knot(span) <= x < knot(span+1)
  double N[4] = {1, 0, 0, 0}, left[4], right[4];
  for (int j = 1; j <= p; ++j) {
    left[j] = x - knot(span + 1 - j);
    right[j] = knot(span + j) - x;
    double saved = 0;
    for (int r = 0; r < j; ++r) {
      const double den = right[r + 1] + left[j - r];
      const double tmp = den != 0 ? N[r] / den : 0;
      N[r] = saved + right[r + 1] * tmp;
      saved = left[j - r] * tmp;
    }
    N[j] = saved;
  }
  for (int k = 0; k <= p; ++k) add(span - p + k, N[k]);
  return b;
}

}  // namespace

SurfacePoint evaluate_surface(const CornsweetSurface& s, const SurfacePiece& pc, double u, double v) {
  const Blend b = blend(s, pc, u);
  const double b0 = (1 - v) * (1 - v), b1 = 2 * v * (1 - v), b2 = v * v;
  const double den = b0 + b1 * b.W + b2;
  const Vec2 xy = (1.0 / den) * (b0 * b.A + b1 * b.B + b2 * b.C);
  return {xy, b0 * b.H / den};
}

SurfaceMesh tessellate(const std::vector<CornsweetSurface>& surfaces, double step, int threads) {
  if (!(step > 0)) throw ArgumentError("cornsweet: tessellate: step must be > 0");
  // per surface: its own vertex / face arrays, concatenated after
  struct Part {
    std::vector<Vec2> pos;
    std::vector<double> val;
    std::vector<int> faces;  // quads, 4 ids each (local)
    std::vector<std::uint8_t> outline;  // SurfaceMesh::face_outline per quad
  };
  std::vector<Part> parts(surfaces.size());
  for_each_index(threads, surfaces.size(), std::size_t{1}, [&](std::size_t si) {
    const CornsweetSurface& s = surfaces[si];
    Part& part = parts[si];
    const auto pieces = surface_pieces(s);
    if (pieces.empty()) return;
    const int n = static_cast<int>(s.columns.size());
    double reach = 0;
    for (const auto& c : s.columns) reach = std::max(reach, norm(c.outer - c.base));
    const int kv = std::clamp(static_cast<int>(std::ceil(reach / step)), 2, 24);
    std::vector<int> prev;  // vertex ids of the previous u sample (shared at piece joins)
    std::vector<int> first;
    bool prev_is_first = false;  // prev is the surface's first u sample
    for (std::size_t pi = 0; pi < pieces.size(); ++pi) {
      const SurfacePiece& pc = pieces[pi];
      const int spans = pc.periodic ? pc.count : pc.count - std::min(3, pc.count - 1);
      for (int sp = 0; sp < spans; ++sp) {
        // span length: the longer of the base and outer control-polygon edges near it
        const int a = (pc.first + sp) % n, b = (pc.first + sp + 1) % n;
        const double len = std::max(norm(s.columns[b].base - s.columns[a].base),
                                    norm(s.columns[b].outer - s.columns[a].outer));
        const int ku = std::clamp(static_cast<int>(std::ceil(len / step)), 1, 64);
        for (int k = (pi == 0 && sp == 0) ? 0 : 1; k <= ku; ++k) {
          const bool last = pi + 1 == pieces.size() && sp + 1 == spans && k == ku;
          std::vector<int> ids(kv + 1);
          if (last && s.closed && !first.empty()) {
            ids = first;  // the loop closes on the first sample
          } else {
            const double u = (sp + double(k) / ku) / spans;
            const Blend bl = blend(s, pc, u);
            for (int j = 0; j <= kv; ++j) {
              const double v = double(j) / kv;
              const double b0 = (1 - v) * (1 - v), b1 = 2 * v * (1 - v), b2 = v * v;
              const double den = b0 + b1 * bl.W + b2;
              ids[j] = static_cast<int>(part.pos.size());
              part.pos.push_back((1.0 / den) * (b0 * bl.A + b1 * bl.B + b2 * bl.C));
              part.val.push_back(b0 * bl.H / den);
              part.val.push_back(static_cast<double>(si));
            }
          }
          const bool at_first = first.empty();
          if (at_first) first = ids;
          if (!prev.empty())
            for (int j = 0; j < kv; ++j) {
              const int q[4] = {prev[j], ids[j], ids[j + 1], prev[j + 1]};
              part.faces.insert(part.faces.end(), q, q + 4);
              // edges: 0 along v = 0, 1 the last sample of an open surface, 2 along v = 1, 3 its first sample
              std::uint8_t o = (j == 0 ? 1 : 0) | (last && !s.closed ? 2 : 0) | (j + 1 == kv ? 4 : 0) |
                               (prev_is_first && !s.closed ? 8 : 0);
              for (int e = 0; e < 4; ++e)
                if (q[e] == q[(e + 1) % 4]) o |= static_cast<std::uint8_t>(16 << e);
              part.outline.push_back(o);
            }
          prev = ids;
          prev_is_first = at_first;
        }
      }
    }
  });
  SurfaceMesh out;
  std::size_t nv = 0, nf = 0;
  for (const Part& p : parts) {
    nv += p.pos.size();
    nf += p.faces.size() / 4;
  }
  out.positions.reserve(nv);
  out.values.reserve(2 * nv);
  out.face_offsets.reserve(nf + 1);
  out.face_vertices.reserve(4 * nf);
  out.face_outline.reserve(nf);
  out.face_offsets.push_back(0);
  for (const Part& p : parts) {
    const int base = static_cast<int>(out.positions.size());
    out.positions.insert(out.positions.end(), p.pos.begin(), p.pos.end());
    out.values.insert(out.values.end(), p.val.begin(), p.val.end());
    out.face_outline.insert(out.face_outline.end(), p.outline.begin(), p.outline.end());
    for (std::size_t f = 0; f < p.faces.size(); f += 4) {
      for (int k = 0; k < 4; ++k) out.face_vertices.push_back(base + p.faces[f + k]);
      out.face_offsets.push_back(static_cast<int>(out.face_vertices.size()));
    }
  }
  return out;
}

}  // namespace surf2d::cornsweet
