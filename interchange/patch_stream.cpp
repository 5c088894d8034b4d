#include "interchange/patch_stream.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/errors.h"

namespace surf2d {
namespace {

// PDF point order of a tensor patch, as (i, j) of p_ij.
constexpr int kOrder[16][2] = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 3}, {2, 3}, {3, 3}, {3, 2},
                               {3, 1}, {3, 0}, {2, 0}, {1, 0}, {1, 1}, {1, 2}, {2, 2}, {2, 1}};
// PDF corner colours c00 c03 c33 c30 as (i, j).
constexpr int kCorner[4][2] = {{0, 0}, {0, 3}, {3, 3}, {3, 0}};
// The edge a flag 1, 2, 3 patch shares: positions in kOrder.
constexpr int kFlagEdge[4][4] = {{0, 1, 2, 3}, {3, 4, 5, 6}, {6, 7, 8, 9}, {9, 10, 11, 0}};

/// Orientation o (0..7): PDF (i, j) -> our point index 4 r + c.
struct Orientations {
  int map[8][4][4];
  Orientations() {
    for (int o = 0; o < 8; ++o)
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          int a = (o & 1) ? 3 - i : i, b = (o & 2) ? 3 - j : j;
          if (o & 4) std::swap(a, b);
          map[o][i][j] = 4 * a + b;
        }
  }
};
const Orientations kOrient;

/// Our corner index (0..3, corner k at rgb 3 k) of point index 4 r + c.
int corner_of(int idx) {
  switch (idx) {
    case 0: return 0;
    case 3: return 1;
    case 15: return 2;
    default: return 3;  // 12
  }
}

inline char* put16(char* p, std::uint32_t v) {
  p[0] = static_cast<char>(v >> 8);
  p[1] = static_cast<char>(v);
  return p + 2;
}
inline char* put(char* p, std::uint32_t v, int bits) {
  for (int s = bits - 8; s >= 0; s -= 8) *p++ = static_cast<char>((v >> s) & 0xff);
  return p;
}

}  // namespace


CoordinateGrid make_grid(const Box2& b, int precision_bits) {
  CoordinateGrid g;
  if (b.empty()) return g;
  const double extent = std::max({b.x1 - b.x0, b.y1 - b.y0, 1e-300});
  g.step = std::ldexp(1.0, static_cast<int>(std::floor(std::log2(extent))) - precision_bits);
  g.x0 = std::floor(b.x0 / g.step) * g.step;
  g.y0 = std::floor(b.y0 / g.step) * g.step;
  return g;
}

std::array<double, 4> PatchChunk::decode(const CoordinateGrid& g) const {
  const double span = (std::ldexp(1.0, coord_bits) - 1) * g.step;
  return {g.at_x(ox), g.at_x(ox) + span, g.at_y(oy), g.at_y(oy) + span};
}

int grid_decimals(const CoordinateGrid& g) {
  // A multiple of 2^-k has exactly k decimals.
  int e = 0;
  std::frexp(g.step, &e);
  return std::clamp(1 - e, 0, 40);
}

std::string pdf_number(double x, int decimals) {
  if (!std::isfinite(x)) throw ArgumentError("pdf_number: non-finite value");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0" || s.empty()) s = "0";
  return s;
}

std::vector<PatchChunk> make_chunks(const TensorPatches& P, const CoordinateGrid& g, int coord_bits, int color_bits,
                                    long long max_patches) {
  if (coord_bits != 16 && coord_bits != 24 && coord_bits != 32)
    throw ArgumentError("vector export: coordinate bits must be 16, 24 or 32");
  if (color_bits != 8 && color_bits != 16) throw ArgumentError("vector export: colour bits must be 8 or 16");
  const long long range = (1LL << coord_bits) - 1;
  std::vector<PatchChunk> out;
  PatchChunk cur;
  cur.coord_bits = coord_bits;
  cur.color_bits = color_bits;
  long long x0 = 0, x1 = -1, y0 = 0, y1 = -1;
  for (long long p = 0; p < P.size(); ++p) {
    long long px0 = LLONG_MAX, px1 = LLONG_MIN, py0 = LLONG_MAX, py1 = LLONG_MIN;
    const double* q = P.xy.data() + 32 * p;
    for (int k = 0; k < 16; ++k) {
      const long long cx = g.code_x(q[2 * k]), cy = g.code_y(q[2 * k + 1]);
      px0 = std::min(px0, cx);
      px1 = std::max(px1, cx);
      py0 = std::min(py0, cy);
      py1 = std::max(py1, cy);
    }
    if (px1 - px0 > range || py1 - py0 > range)
      throw ArgumentError("vector export: patch " + std::to_string(p) + " spans more than 2^" +
                          std::to_string(coord_bits) + " grid steps; use more coordinate bits");
    const bool empty = cur.last == cur.first;
    const long long nx0 = empty ? px0 : std::min(x0, px0), nx1 = empty ? px1 : std::max(x1, px1);
    const long long ny0 = empty ? py0 : std::min(y0, py0), ny1 = empty ? py1 : std::max(y1, py1);
    if (!empty && (nx1 - nx0 > range || ny1 - ny0 > range || cur.last - cur.first >= max_patches)) {
      cur.ox = x0;
      cur.oy = y0;
      out.push_back(cur);
      cur.first = cur.last = p;
      x0 = px0;
      x1 = px1;
      y0 = py0;
      y1 = py1;
    } else {
      x0 = nx0;
      x1 = nx1;
      y0 = ny0;
      y1 = ny1;
    }
    cur.last = p + 1;
  }
  if (cur.last > cur.first) {
    cur.ox = x0;
    cur.oy = y0;
    out.push_back(cur);
  }
  return out;
}

std::string encode_patch_stream(const TensorPatches& P, const CoordinateGrid& g, const PatchChunk& ch,
                                bool share_edges, long long* shared) {
  const int cb = ch.coord_bits, kb = ch.color_bits;
  const size_t max_patch = 1 + 32 * static_cast<size_t>(cb / 8) + 12 * static_cast<size_t>(kb / 8);
  std::string out(static_cast<size_t>(ch.last - ch.first) * max_patch, '\0');
  char* w = out.data();
  const double kmax = std::ldexp(1.0, kb) - 1;
  auto pt = [&](long long p, int idx) { return P.xy.data() + 32 * p + 2 * idx; };
  auto col = [&](long long p, int k) { return P.rgb.data() + 12 * p + 3 * k; };
  auto put_point = [&](long long p, int idx) {
    const double* q = pt(p, idx);
    const auto cx = static_cast<std::uint32_t>(g.code_x(q[0]) - ch.ox);
    const auto cy = static_cast<std::uint32_t>(g.code_y(q[1]) - ch.oy);
    if (cb == 16) {
      w = put16(w, cx);
      w = put16(w, cy);
    } else {
      w = put(w, cx, cb);
      w = put(w, cy, cb);
    }
  };
  auto put_color = [&](long long p, int k) {
    const float* c = col(p, k);
    for (int i = 0; i < 3; ++i) {
      const auto v = static_cast<std::uint32_t>(std::clamp(std::nearbyint(static_cast<double>(c[i]) * kmax), 0.0, kmax));
      w = kb == 16 ? put16(w, v) : put(w, v, 8);
    }
  };
  long long n_shared = 0;
  int prev_o = 0;
  for (long long p = ch.first; p < ch.last; ++p) {
    int flag = 0, orient = 0;
    if (share_edges && p > ch.first) {
      // Find a flag edge of the previous patch that is an edge of this one.
      for (int fl = 1; fl <= 3 && flag == 0; ++fl) {
        int e[4];
        for (int k = 0; k < 4; ++k) e[k] = kOrient.map[prev_o][kOrder[kFlagEdge[fl][k]][0]][kOrder[kFlagEdge[fl][k]][1]];
        const double* e0 = pt(p - 1, e[0]);
        for (int o = 0; o < 8 && flag == 0; ++o) {
          if (std::memcmp(pt(p, kOrient.map[o][0][0]), e0, 2 * sizeof(double)) != 0) continue;
          bool same = true;
          for (int k = 1; k < 4 && same; ++k)
            same = std::memcmp(pt(p, kOrient.map[o][0][k]), pt(p - 1, e[k]), 2 * sizeof(double)) == 0;
          if (!same) continue;
          // The implicit colours are those of the shared edge's ends.
          if (std::memcmp(col(p, corner_of(kOrient.map[o][0][0])), col(p - 1, corner_of(e[0])), 3 * sizeof(float)) != 0 ||
              std::memcmp(col(p, corner_of(kOrient.map[o][0][3])), col(p - 1, corner_of(e[3])), 3 * sizeof(float)) != 0)
            continue;
          flag = fl;
          orient = o;
        }
      }
    }
    *w++ = static_cast<char>(flag);
    for (int k = flag == 0 ? 0 : 4; k < 16; ++k) put_point(p, kOrient.map[orient][kOrder[k][0]][kOrder[k][1]]);
    for (int k = flag == 0 ? 0 : 2; k < 4; ++k) put_color(p, corner_of(kOrient.map[orient][kCorner[k][0]][kCorner[k][1]]));
    if (flag) ++n_shared;
    prev_o = orient;
  }
  out.resize(static_cast<size_t>(w - out.data()));
  if (shared) *shared = n_shared;
  return out;
}

}  // namespace surf2d
