#include "cornsweet/edges.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cornsweet/smooth.h"
#include "core/errors.h"
#include "core/parallel.h"

namespace surf2d::cornsweet {

double Chain::length() const {
  double s = 0;
  for (std::size_t i = 1; i < points.size(); ++i) s += norm(points[i] - points[i - 1]);
  if (closed && points.size() > 2) s += norm(points.front() - points.back());
  return s;
}

Mask detect_edges(const Plane& lstar, const EdgeOptions& o, const Plane* pa, const Plane* pb, int threads) {
  if (lstar.empty()) throw ArgumentError("cornsweet: detect_edges: empty image");
  if ((pa == nullptr) != (pb == nullptr)) throw ArgumentError("cornsweet: detect_edges: give both a* and b*, or neither");
  const bool color = pa != nullptr;
  if (color && (pa->width != lstar.width || pa->height != lstar.height || pb->width != lstar.width ||
                 pb->height != lstar.height))
    throw ArgumentError("cornsweet: detect_edges: the L*, a* and b* planes differ in size");
  if (!(o.low > 0) || !(o.high >= o.low))
    throw ArgumentError("cornsweet: edge thresholds must satisfy 0 < low <= high, got low " + std::to_string(o.low) +
                        ", high " + std::to_string(o.high));
  if (o.smooth_lambda < 0 || !(o.smooth_sigma > 0))
    throw ArgumentError("cornsweet: edge smoothing needs lambda >= 0 and sigma > 0");
  const int W = lstar.width, H = lstar.height;
  auto view = [](const Plane& p) { return cv::Mat(p.height, p.width, CV_32F, const_cast<float*>(p.v.data())); };
  cv::Mat smooth;
  std::vector<float> src;  // smoothed in place; `smooth` is a view of it
  if (o.smooth_lambda > 0) {
    // the guide: L* scaled by 2.55, a* and b* as they are (the sigma is given
    // in L* units, also scaled by 2.55: the units of an 8-bit L* guide)
    const int C = color ? 3 : 1;
    const std::size_t n = std::size_t(W) * H;
    std::vector<float> guide(n * C);
    src.resize(n * C);
    for_range(threads, n, std::size_t{16384}, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i != e; ++i) {
        guide[i * C] = 2.55f * lstar.v[i];
        src[i * C] = lstar.v[i];
        if (color) {
          guide[i * C + 1] = pa->v[i];
          guide[i * C + 2] = pb->v[i];
          src[i * C + 1] = pa->v[i];
          src[i * C + 2] = pb->v[i];
        }
      }
    });
    fast_global_smoother(guide, C, src, C, src, W, H, o.smooth_lambda, o.smooth_sigma * 2.55, /*iterations=*/3, threads);
    smooth = cv::Mat(H, W, CV_32FC(C), src.data());
  } else if (color) {  // L*, a*, b* as they are
    cv::merge(std::vector<cv::Mat>{view(lstar), view(*pa), view(*pb)}, smooth);
  } else {
    smooth = view(lstar);
  }
  // Sobel (3x3) answers a step of contrast d with 4 d; per pixel the channel
  // with the largest gradient gives (dx, dy), stored as 16-bit integers at 8
  // units per CIELAB unit for Canny's hysteresis
  constexpr double kScale = 8;
  cv::Mat dx, dy;
  // (OpenCV's Sobel runs on one thread: the two derivatives side by side)
  for_each_index(threads, 2, 1, [&](int k) {
    if (k == 0)
      cv::Sobel(smooth, dx, CV_32F, 1, 0, 3);
    else
      cv::Sobel(smooth, dy, CV_32F, 0, 1, 3);
  });
  const int C = smooth.channels();
  cv::Mat dx16(H, W, CV_16S), dy16(H, W, CV_16S);
  for_each_index(threads, H, 16, [&](int y) {
    const float* gx = dx.ptr<float>(y);
    const float* gy = dy.ptr<float>(y);
    std::int16_t* ox = dx16.ptr<std::int16_t>(y);
    std::int16_t* oy = dy16.ptr<std::int16_t>(y);
    for (int x = 0; x < W; ++x) {
      int best = 0;
      float mag = -1;
      for (int c = 0; c < C; ++c) {
        const float m = gx[x * C + c] * gx[x * C + c] + gy[x * C + c] * gy[x * C + c];
        if (m > mag) {
          mag = m;
          best = c;
        }
      }
      ox[x] = cv::saturate_cast<std::int16_t>(kScale * gx[x * C + best]);
      oy[x] = cv::saturate_cast<std::int16_t>(kScale * gy[x * C + best]);
    }
  });
  cv::Mat edges;
  cv::Canny(dx16, dy16, edges, 4 * kScale * o.low, 4 * kScale * o.high, true);
  Mask m(W, H);
  for_each_index(threads, H, 16, [&](int y) {
    const std::uint8_t* row = edges.ptr<std::uint8_t>(y);
    for (int x = 0; x < W; ++x) m.at(x, y) = row[x] ? 1 : 0;
  });
  return m;
}

namespace {

constexpr int kDx[8] = {1, 0, -1, 0, 1, -1, -1, 1};  // 4-neighbours first
constexpr int kDy[8] = {0, 1, 0, -1, 1, 1, -1, -1};

struct Linker {
  int W = 0, H = 0;
  std::vector<std::uint8_t> on;      // thinned mask
  std::vector<int> cluster;          // junction cluster per pixel, -1
  std::vector<std::uint8_t> used;    // pixel consumed by a chain
  std::vector<Vec2> centre;          // per cluster

  bool is_on(int x, int y) const { return x >= 0 && y >= 0 && x < W && y < H && on[std::size_t(y) * W + x]; }
  int idx(int x, int y) const { return y * W + x; }
  int degree(int x, int y) const {
    int n = 0;
    for (int k = 0; k < 8; ++k) n += is_on(x + kDx[k], y + kDy[k]);
    return n;
  }
  int junction_at(int x, int y) const {
    return (x >= 0 && y >= 0 && x < W && y < H) ? cluster[idx(x, y)] : -1;
  }
};

/// Zhang-Suen thinning in place, on the list of set pixels only (OpenCV's
/// ximgproc::thinning sweeps the whole image per iteration: 1.2 s on a 1.2 MP
/// edge mask against a few ms here). O(set pixels x iterations).
void thin(std::vector<std::uint8_t>& on, int W, int H) {
  std::vector<int> list;
  for (int i = 0; i < W * H; ++i)
    if (on[i]) list.push_back(i);
  auto get = [&](int x, int y) -> int { return x >= 0 && y >= 0 && x < W && y < H && on[y * W + x]; };
  std::vector<int> del;
  for (bool changed = true; changed;) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      del.clear();
      for (int i : list) {
        if (!on[i]) continue;
        const int x = i % W, y = i / W;
        // P2..P9: N, NE, E, SE, S, SW, W, NW
        const int p[8] = {get(x, y - 1), get(x + 1, y - 1), get(x + 1, y), get(x + 1, y + 1),
                          get(x, y + 1), get(x - 1, y + 1), get(x - 1, y), get(x - 1, y - 1)};
        int b = 0, a = 0;
        for (int k = 0; k < 8; ++k) {
          b += p[k];
          a += !p[k] && p[(k + 1) % 8];
        }
        if (b < 2 || b > 6 || a != 1) continue;
        const bool ok = pass == 0 ? (!(p[0] && p[2] && p[4]) && !(p[2] && p[4] && p[6]))
                                  : (!(p[0] && p[2] && p[6]) && !(p[0] && p[4] && p[6]));
        if (ok) del.push_back(i);
      }
      for (int i : del) on[i] = 0;
      changed |= !del.empty();
    }
    list.erase(std::remove_if(list.begin(), list.end(), [&](int i) { return !on[i]; }), list.end());
  }
}

struct RawChain {
  std::vector<Pixel> px;
  int j[2] = {-1, -1};
  bool closed = false;
};

}  // namespace

EdgeNetwork link_edges(const Mask& edges, const LinkOptions& o) {
  Linker L;
  L.W = edges.width;
  L.H = edges.height;
  EdgeNetwork net;
  net.width = L.W;
  net.height = L.H;
  if (L.W == 0 || L.H == 0) return net;
  L.on.assign(std::size_t(L.W) * L.H, 0);
  for (int y = 0; y < L.H; ++y)
    for (int x = 0; x < L.W; ++x) L.on[L.idx(x, y)] = edges.at(x, y) ? 1 : 0;
  thin(L.on, L.W, L.H);
  // Thinning leaves 4-connected staircases ("##" steps) in which every
  // pixel has three neighbours. Remove every pixel whose neighbours stay
  // 8-connected among themselves without it (and that is not an end), in
  // raster order with immediate updates: the result is a minimal 8-connected
  // skeleton with the same connectivity.
  for (int y = 0; y < L.H; ++y)
    for (int x = 0; x < L.W; ++x) {
      if (!L.on[L.idx(x, y)]) continue;
      // the ring of 8 neighbours in circular order
      static constexpr int rx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
      static constexpr int ry[8] = {0, 1, 1, 1, 0, -1, -1, -1};
      bool ring[8];
      int count = 0;
      for (int k = 0; k < 8; ++k) count += ring[k] = L.is_on(x + rx[k], y + ry[k]);
      if (count < 2) continue;
      // components of the set ring pixels under 8-adjacency: consecutive ring
      // pixels are adjacent, and so are two 4-neighbours around a corner
      // (ring positions k and k + 2 for even k, through the diagonal k + 1)
      int parent[8];
      for (int k = 0; k < 8; ++k) parent[k] = k;
      auto root = [&](int a) {
        while (parent[a] != a) a = parent[a];
        return a;
      };
      auto unite = [&](int a, int b) { parent[root(a)] = root(b); };
      for (int k = 0; k < 8; ++k) {
        if (!ring[k]) continue;
        if (ring[(k + 1) % 8]) unite(k, (k + 1) % 8);
        if (k % 2 == 0 && ring[(k + 2) % 8]) unite(k, (k + 2) % 8);
      }
      int components = 0;
      for (int k = 0; k < 8; ++k) components += ring[k] && root(k) == k;
      if (components == 1) L.on[L.idx(x, y)] = 0;
    }
  // junction pixels and their 8-connected clusters
  L.cluster.assign(L.on.size(), -1);
  std::vector<std::uint8_t> junction(L.on.size(), 0);
  for (int y = 0; y < L.H; ++y)
    for (int x = 0; x < L.W; ++x)
      if (L.on[L.idx(x, y)] && L.degree(x, y) >= 3) junction[L.idx(x, y)] = 1;
  for (int y = 0; y < L.H; ++y)
    for (int x = 0; x < L.W; ++x) {
      if (!junction[L.idx(x, y)] || L.cluster[L.idx(x, y)] >= 0) continue;
      const int id = static_cast<int>(L.centre.size());
      std::vector<Pixel> stack{{x, y}};
      L.cluster[L.idx(x, y)] = id;
      double sx = 0, sy = 0;
      int n = 0;
      while (!stack.empty()) {
        const Pixel p = stack.back();
        stack.pop_back();
        sx += p.x + 0.5;
        sy += p.y + 0.5;
        ++n;
        for (int k = 0; k < 8; ++k) {
          const int qx = p.x + kDx[k], qy = p.y + kDy[k];
          if (qx < 0 || qy < 0 || qx >= L.W || qy >= L.H) continue;
          const int q = L.idx(qx, qy);
          if (junction[q] && L.cluster[q] < 0) {
            L.cluster[q] = id;
            stack.push_back({qx, qy});
          }
        }
      }
      L.centre.push_back({sx / n, sy / n});
    }
  L.used.assign(L.on.size(), 0);
  for (std::size_t i = 0; i < L.on.size(); ++i)
    if (junction[i]) L.used[i] = 1;

  std::vector<RawChain> raw;
  // walk from `start` (not used) along unused non-junction pixels
  auto walk = [&](Pixel start, int from_junction) {
    RawChain c;
    c.j[0] = from_junction;
    Pixel p = start;
    L.used[L.idx(p.x, p.y)] = 1;
    c.px.push_back(p);
    for (;;) {
      bool moved = false;
      for (int k = 0; k < 8; ++k) {
        const int qx = p.x + kDx[k], qy = p.y + kDy[k];
        if (!L.is_on(qx, qy) || L.used[L.idx(qx, qy)]) continue;
        p = {qx, qy};
        L.used[L.idx(qx, qy)] = 1;
        c.px.push_back(p);
        moved = true;
        break;
      }
      if (!moved) break;
    }
    // the junction the walk ended next to: another one than the start's if
    // there is one (else the start's: a loop through it, or a stub)
    int end = -1;
    for (int k = 0; k < 8; ++k) {
      const int jn = L.junction_at(p.x + kDx[k], p.y + kDy[k]);
      if (jn < 0) continue;
      if (end < 0 || (end == from_junction && jn != from_junction)) end = jn;
    }
    c.j[1] = end;
    raw.push_back(std::move(c));
  };
  // 1. from free ends
  for (int y = 0; y < L.H; ++y)
    for (int x = 0; x < L.W; ++x)
      if (L.on[L.idx(x, y)] && !L.used[L.idx(x, y)] && L.degree(x, y) <= 1) walk({x, y}, -1);
  // 2. from junctions
  for (int y = 0; y < L.H; ++y)
    for (int x = 0; x < L.W; ++x) {
      const int jn = L.cluster[L.idx(x, y)];
      if (jn < 0) continue;
      for (int k = 0; k < 8; ++k) {
        const int qx = x + kDx[k], qy = y + kDy[k];
        if (L.is_on(qx, qy) && !L.used[L.idx(qx, qy)]) walk({qx, qy}, jn);
      }
    }
  // 3. loops
  for (int y = 0; y < L.H; ++y)
    for (int x = 0; x < L.W; ++x)
      if (L.on[L.idx(x, y)] && !L.used[L.idx(x, y)]) {
        walk({x, y}, -1);
        raw.back().closed = true;
        raw.back().j[1] = -1;
      }

  // ---- graph clean-up: chains as point lists with junction ends ----------
  const int nj = static_cast<int>(L.centre.size());
  std::vector<int> parent(nj);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int a) { return parent[a] == a ? a : parent[a] = find(parent[a]); };
  std::vector<Vec2> jpos = L.centre;
  std::vector<int> jweight(nj, 1);
  struct C {
    std::vector<Vec2> pts;  // pixel centres only (junction points added at the end)
    int j[2];
    bool closed;
    bool alive = true;
    double length() const {
      double s = 0;
      for (std::size_t i = 1; i < pts.size(); ++i) s += norm(pts[i] - pts[i - 1]);
      return s;
    }
  };
  std::vector<C> cs;
  for (const RawChain& r : raw) {
    C c;
    for (Pixel p : r.px) c.pts.push_back({p.x + 0.5, p.y + 0.5});
    c.j[0] = r.j[0];
    c.j[1] = r.j[1];
    c.closed = r.closed;
    cs.push_back(std::move(c));
  }
  auto full_length = [&](const C& c) {
    double s = c.length();
    if (c.closed) return s + (c.pts.size() > 2 ? norm(c.pts.front() - c.pts.back()) : 0);
    for (int e = 0; e < 2; ++e)
      if (c.j[e] >= 0) s += norm(jpos[find(c.j[e])] - (e == 0 ? c.pts.front() : c.pts.back()));
    return s;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (C& c : cs)
      for (int e = 0; e < 2; ++e)
        if (c.j[e] >= 0) c.j[e] = find(c.j[e]);
    // bridges and tiny self-loops
    for (C& c : cs) {
      if (!c.alive || c.closed || c.j[0] < 0 || c.j[1] < 0) continue;
      if (full_length(c) >= o.bridge_length && find(c.j[0]) != find(c.j[1])) continue;
      c.j[0] = find(c.j[0]);
      c.j[1] = find(c.j[1]);
      if (c.j[0] != c.j[1]) {
        const int a = c.j[0], b = c.j[1];
        const double wa = jweight[a], wb = jweight[b];
        jpos[a] = (1.0 / (wa + wb)) * (wa * jpos[a] + wb * jpos[b]);
        jweight[a] += jweight[b];
        parent[b] = a;
      } else if (full_length(c) >= o.bridge_length) {
        continue;  // a real loop through one junction: split later
      }
      c.alive = false;
      changed = true;
    }
    if (changed) continue;
    // short spurs and short isolated pieces
    for (C& c : cs) {
      if (!c.alive) continue;
      const bool free_end = c.closed ? false : (c.j[0] < 0 || c.j[1] < 0);
      if ((free_end || (c.closed && c.pts.size() < 3)) && full_length(c) < o.min_length) {
        c.alive = false;
        changed = true;
      }
      if (c.closed && full_length(c) < o.min_length) {
        c.alive = false;
        changed = true;
      }
    }
    if (changed) continue;
    // junctions of degree 1 (a free end now) and 2 (join the two chains)
    std::vector<std::vector<std::pair<int, int>>> ends(nj);
    for (int i = 0; i < static_cast<int>(cs.size()); ++i)
      if (cs[i].alive && !cs[i].closed)
        for (int e = 0; e < 2; ++e)
          if (cs[i].j[e] >= 0) ends[cs[i].j[e]].push_back({i, e});
    for (int j = 0; j < nj && !changed; ++j) {
      if (find(j) != j) continue;
      if (ends[j].size() == 1) {
        auto [i, e] = ends[j][0];
        C& c = cs[i];
        // keep the junction point as the chain's end
        if (e == 0) c.pts.insert(c.pts.begin(), jpos[j]);
        else c.pts.push_back(jpos[j]);
        c.j[e] = -1;
        changed = true;
      } else if (ends[j].size() == 2) {
        auto [i1, e1] = ends[j][0];
        auto [i2, e2] = ends[j][1];
        if (i1 == i2) {  // a loop through a junction of nothing else: a closed chain
          C& c = cs[i1];
          c.pts.push_back(jpos[j]);
          c.j[0] = c.j[1] = -1;
          c.closed = true;
        } else {
          C& a = cs[i1];
          C& b = cs[i2];
          // orient a to end at j and b to start at j
          if (e1 == 0) {
            std::reverse(a.pts.begin(), a.pts.end());
            std::swap(a.j[0], a.j[1]);
          }
          if (e2 == 1) {
            std::reverse(b.pts.begin(), b.pts.end());
            std::swap(b.j[0], b.j[1]);
          }
          a.pts.push_back(jpos[j]);
          a.pts.insert(a.pts.end(), b.pts.begin(), b.pts.end());
          a.j[1] = b.j[1];
          b.alive = false;
        }
        changed = true;
      }
    }
  }
  // ---- output: split loops through one junction, add junction points ------
  std::vector<int> jmap(nj, -1);
  auto out_junction = [&](int j) {
    if (jmap[j] < 0) {
      jmap[j] = static_cast<int>(net.junctions.size());
      net.junctions.push_back(jpos[j]);
    }
    return jmap[j];
  };
  auto emit = [&](std::vector<Vec2> pts, int ja, int jb, bool closed) {
    Chain ch;
    ch.closed = closed;
    if (!closed) {
      if (ja >= 0) {
        const Vec2 p = net.junctions[ja];
        if (pts.empty() || !(pts.front() == p)) pts.insert(pts.begin(), p);
      }
      if (jb >= 0) {
        const Vec2 p = net.junctions[jb];
        if (pts.empty() || !(pts.back() == p)) pts.push_back(p);
      }
    }
    ch.points = std::move(pts);
    ch.junction[0] = ja;
    ch.junction[1] = jb;
    if (ch.points.size() >= (closed ? 3u : 2u)) net.chains.push_back(std::move(ch));
  };
  for (C& c : cs) {
    if (!c.alive) continue;
    if (c.closed) {
      emit(c.pts, -1, -1, true);
      continue;
    }
    const int ja = c.j[0] >= 0 ? out_junction(find(c.j[0])) : -1;
    const int jb = c.j[1] >= 0 ? out_junction(find(c.j[1])) : -1;
    if (ja >= 0 && ja == jb && c.pts.size() >= 3) {
      const std::size_t mid = c.pts.size() / 2;
      const int jm = static_cast<int>(net.junctions.size());
      net.junctions.push_back(c.pts[mid]);
      emit(std::vector<Vec2>(c.pts.begin(), c.pts.begin() + mid), ja, jm, false);
      emit(std::vector<Vec2>(c.pts.begin() + mid + 1, c.pts.end()), jm, jb, false);
      continue;
    }
    emit(c.pts, ja, jb, false);
  }
  return net;
}

Mask rasterize_chains(const EdgeNetwork& net) {
  Mask m(net.width, net.height);
  for (const Chain& c : net.chains)
    for (Vec2 p : c.points) {
      const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
      if (m.inside(x, y)) m.at(x, y) = 1;
    }
  return m;
}

}  // namespace surf2d::cornsweet
