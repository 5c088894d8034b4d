#include "interchange/patch_stream.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "halfedge/errors.h"

namespace surf2d {
namespace {

// PDF point order of a tensor patch, as (i, j) of p_ij.
constexpr int kOrder[16][2] = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 3}, {2, 3}, {3, 3}, {3, 2},
                               {3, 1}, {3, 0}, {2, 0}, {1, 0}, {1, 1}, {1, 2}, {2, 2}, {2, 1}};
// PDF corner colours c00 c03 c33 c30 as (i, j).
constexpr int kCorner[4][2] = {{0, 0}, {0, 3}, {3, 3}, {3, 0}};
// The edge a flag 1, 2, 3 patch shares: positions in kOrder.
constexpr int kFlagEdge[4][4] = {{0, 1, 2, 3}, {3, 4, 5, 6}, {6, 7, 8, 9}, {9, 10, 11, 0}};

/// Orientation o (0..7): PDF (i, j) -> our (r, c).
void to_ours(int o, int i, int j, int& r, int& c) {
  const int a = (o & 1) ? 3 - i : i, b = (o & 2) ? 3 - j : j;
  if (o & 4) {
    r = b;
    c = a;
  } else {
    r = a;
    c = b;
  }
}

int our_corner(int r, int c) { return r == 0 ? (c == 0 ? 0 : 1) : (c == 0 ? 3 : 2); }

struct BitWriter {
  std::string& out;
  void put(std::uint32_t v, int bits) {
    for (int s = bits - 8; s >= 0; s -= 8) out.push_back(static_cast<char>((v >> s) & 0xff));
  }
};

}  // namespace

Box2 decode_box(const Box2& b) {
  if (b.empty()) return {0, 0, 1, 1};
  const double w = b.x1 - b.x0, h = b.y1 - b.y0;
  const double m = std::max({w, h, std::fabs(b.x0), std::fabs(b.y0), std::fabs(b.x1), std::fabs(b.y1), 1e-9}) * 1e-6;
  return {b.x0 - m, b.y0 - m, b.x1 + m, b.y1 + m};
}

double decoded_coordinate(double x, double lo, double hi, int bits) {
  const double maxc = std::ldexp(1.0, bits) - 1;
  const double q = std::clamp(std::nearbyint((x - lo) / (hi - lo) * maxc), 0.0, maxc);
  return lo + q * (hi - lo) / maxc;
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

std::string encode_patch_stream(const TensorPatches& P, long long first, long long last, const PatchStreamFormat& f,
                                long long* shared) {
  if (f.coord_bits != 8 && f.coord_bits != 16 && f.coord_bits != 24 && f.coord_bits != 32)
    throw ArgumentError("encode_patch_stream: coord_bits must be 8, 16, 24 or 32");
  if (f.colour_bits != 8 && f.colour_bits != 16) throw ArgumentError("encode_patch_stream: colour_bits must be 8 or 16");
  if (f.decode.empty() || !(f.decode.x1 > f.decode.x0) || !(f.decode.y1 > f.decode.y0))
    throw ArgumentError("encode_patch_stream: empty decode box");
  std::string out;
  out.reserve(static_cast<size_t>(last - first) * (1 + 16 * f.coord_bits / 4 + 12 * f.colour_bits / 8));
  BitWriter w{out};
  const double cmax = std::ldexp(1.0, f.coord_bits) - 1;
  const double sx = cmax / (f.decode.x1 - f.decode.x0), sy = cmax / (f.decode.y1 - f.decode.y0);
  const double kmax = std::ldexp(1.0, f.colour_bits) - 1;
  auto code = [&](double v, double lo, double s) {
    return static_cast<std::uint32_t>(std::clamp(std::nearbyint((v - lo) * s), 0.0, cmax));
  };
  auto pt = [&](long long p, int r, int c) { return P.xy.data() + 32 * p + 2 * (4 * r + c); };
  auto col = [&](long long p, int k) { return P.rgb.data() + 12 * p + 3 * k; };
  auto put_point = [&](long long p, int r, int c) {
    const double* q = pt(p, r, c);
    w.put(code(q[0], f.decode.x0, sx), f.coord_bits);
    w.put(code(q[1], f.decode.y0, sy), f.coord_bits);
  };
  auto put_colour = [&](long long p, int k) {
    const float* c = col(p, k);
    for (int ch = 0; ch < 3; ++ch)
      w.put(static_cast<std::uint32_t>(std::clamp(std::nearbyint(static_cast<double>(c[ch]) * kmax), 0.0, kmax)),
            f.colour_bits);
  };
  long long n_shared = 0;
  int prev_o = 0;
  for (long long p = first; p < last; ++p) {
    int flag = 0, orient = 0;
    if (p > first) {
      // Find a flag edge of the previous patch that is an edge of this one.
      for (int fl = 1; fl <= 3 && flag == 0; ++fl) {
        int er[4], ec[4];
        for (int k = 0; k < 4; ++k) to_ours(prev_o, kOrder[kFlagEdge[fl][k]][0], kOrder[kFlagEdge[fl][k]][1], er[k], ec[k]);
        for (int o = 0; o < 8 && flag == 0; ++o) {
          bool same = true;
          for (int k = 0; k < 4 && same; ++k) {
            int r, c;
            to_ours(o, 0, k, r, c);
            same = std::memcmp(pt(p, r, c), pt(p - 1, er[k], ec[k]), 2 * sizeof(double)) == 0;
          }
          if (!same) continue;
          // The implicit colours are those of the shared edge's ends.
          int r0, c0, r3, c3;
          to_ours(o, 0, 0, r0, c0);
          to_ours(o, 0, 3, r3, c3);
          if (std::memcmp(col(p, our_corner(r0, c0)), col(p - 1, our_corner(er[0], ec[0])), 3 * sizeof(float)) != 0 ||
              std::memcmp(col(p, our_corner(r3, c3)), col(p - 1, our_corner(er[3], ec[3])), 3 * sizeof(float)) != 0)
            continue;
          flag = fl;
          orient = o;
        }
      }
    }
    w.put(static_cast<std::uint32_t>(flag), 8);
    for (int k = flag == 0 ? 0 : 4; k < 16; ++k) {
      int r, c;
      to_ours(orient, kOrder[k][0], kOrder[k][1], r, c);
      put_point(p, r, c);
    }
    for (int k = flag == 0 ? 0 : 2; k < 4; ++k) {
      int r, c;
      to_ours(orient, kCorner[k][0], kCorner[k][1], r, c);
      put_colour(p, our_corner(r, c));
    }
    if (flag) ++n_shared;
    prev_o = orient;
  }
  if (shared) *shared = n_shared;
  return out;
}

}  // namespace surf2d
