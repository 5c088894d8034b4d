// Primvar descriptors (subdivide/primvar.h): any layout of any channels goes
// through the same tables, and every value is bit-identical to evaluating
// that primvar alone in a packed buffer; Attribute follows the colour rules.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/errors.h"
#include "subdivide/refiner.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;

namespace {

struct Primvar {
  PrimvarDesc desc;
  std::vector<double> packed;  // the same values, packed (desc.length per vertex)
};

// An interleaved buffer of stride 9: a 1-wide attribute, xy, colour, a
// 2-wide attribute, one unused slot (offsets 0, 1, 3, 6; slot 8 unused).
struct Layout {
  static constexpr int kStride = 9;
  std::vector<PrimvarDesc> descs{{0, 1, kStride, Channel::Attribute},
                                 {1, 2, kStride, Channel::Position},
                                 {3, 3, kStride, Channel::Color},
                                 {6, 2, kStride, Channel::Attribute}};
};

std::vector<double> interleave(const std::vector<Primvar>& pv, int n, int stride) {
  std::vector<double> buf(static_cast<size_t>(n) * stride, -7.0);
  for (const Primvar& p : pv)
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < p.desc.length; ++c)
        buf[p.desc.offset + static_cast<size_t>(v) * stride + c] = p.packed[static_cast<size_t>(v) * p.desc.length + c];
  return buf;
}

std::vector<double> extract(const std::vector<double>& buf, const PrimvarDesc& d, int n) {
  std::vector<double> out(static_cast<size_t>(n) * d.length);
  for (int v = 0; v < n; ++v)
    for (int c = 0; c < d.length; ++c) out[static_cast<size_t>(v) * d.length + c] = buf[d.offset + v * d.stride + c];
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Primvar, InterleavedLayoutEqualsPackedEvaluationBitForBit) {
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 4; ++trial) {
    Mesh m;
    while (m.num_faces() == 0) m = test::random_grid_mesh(rng, 6, 5);
    for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
      for (bool interp : {false, true}) {
        RefineOptions o;
        o.scheme = s;
        o.levels = 3;
        o.interpolate_positions = interp;
        const Refiner r(m, o);
        const Layout layout;
        std::uniform_real_distribution<double> u(-2, 2);
        std::vector<Primvar> pv;
        for (const PrimvarDesc& d : layout.descs) {
          Primvar p{d, {}};
          p.packed.resize(static_cast<size_t>(r.num_vertices(0)) * d.length);
          for (double& x : p.packed) x = u(rng);
          pv.push_back(p);
        }
        std::vector<double> cur = interleave(pv, r.num_vertices(0), Layout::kStride);
        for (int k = 0; k <= o.levels; ++k) {
          const int n = r.num_vertices(k);
          // Limits of this level, interleaved and packed.
          std::vector<double> lim(cur.size(), -7.0);
          r.limit(k, cur.data(), layout.descs, lim.data(), layout.descs);
          for (Primvar& p : pv) {
            std::vector<double> want(p.packed.size());
            r.limit(k, p.desc.channel, p.packed, want, p.desc.length);
            ASSERT_TRUE(same_bits(extract(lim, p.desc, n), want)) << "limit, level " << k << " " << to_string(s);
            ++checked;
          }
          EXPECT_EQ(lim[8], -7.0);  // the unused slot is not written
          if (k == o.levels) break;
          // One step.
          const int n1 = r.num_vertices(k + 1);
          std::vector<double> next(static_cast<size_t>(n1) * Layout::kStride, -7.0);
          r.apply(k, cur.data(), layout.descs, next.data(), layout.descs);
          for (Primvar& p : pv) {
            std::vector<double> want(static_cast<size_t>(n1) * p.desc.length);
            r.apply(k, p.desc.channel, p.packed, want, p.desc.length);
            ASSERT_TRUE(same_bits(extract(next, p.desc, n1), want)) << "step " << k << " " << to_string(s);
            p.packed = want;
            ++checked;
          }
          EXPECT_EQ(next[8], -7.0);
          cur.swap(next);
        }
      }
  }
  EXPECT_EQ(checked, 4 * 6 * 4 * 7);
}

TEST(Primvar, AttributesFollowTheColorRules) {
  // In the ternary first step a colour (and any attribute) copies its
  // control vertex's value; positions do not.
  std::mt19937 rng(3);
  Mesh m;
  while (m.num_faces() == 0) m = test::random_grid_mesh(rng, 5, 5);
  RefineOptions o;
  o.levels = 2;
  const Refiner r(m, o);
  std::vector<double> h(r.num_vertices(0));
  for (int v = 0; v < r.num_vertices(0); ++v) h[v] = v * 1.5 - 3;
  std::vector<double> as_attr(r.num_vertices(1)), as_color(r.num_vertices(1)), as_pos(r.num_vertices(1));
  r.apply(0, Channel::Attribute, h, as_attr, 1);
  r.apply(0, Channel::Color, h, as_color, 1);
  r.apply(0, Channel::Position, h, as_pos, 1);
  EXPECT_TRUE(same_bits(as_attr, as_color));
  EXPECT_FALSE(same_bits(as_attr, as_pos));
  // Every level-1 value is some control value (the colour rule copies).
  for (double x : as_attr) EXPECT_NE(std::find(h.begin(), h.end(), x), h.end()) << x;
}

TEST(Primvar, BadDescriptorsAreRefusedNamingThem) {
  std::mt19937 rng(5);
  Mesh m;
  while (m.num_faces() == 0) m = test::random_grid_mesh(rng, 3, 3);
  RefineOptions o;
  o.levels = 1;
  const Refiner r(m, o);
  std::vector<double> src(r.num_vertices(0) * 4), dst(r.num_vertices(1) * 4);
  auto message = [&](PrimvarDesc a, PrimvarDesc b) -> std::string {
    try {
      r.apply(0, src.data(), a, dst.data(), b);
    } catch (const ArgumentError& e) {
      return e.what();
    }
    return "no throw";
  };
  EXPECT_NE(message({0, 3, 2, Channel::Color}, {0, 3, 2, Channel::Color}).find("stride >= length"),
            std::string::npos);
  EXPECT_NE(message({-1, 1, 4, Channel::Color}, {0, 1, 4, Channel::Color}).find("offset -1"), std::string::npos);
  EXPECT_NE(message({0, 2, 4, Channel::Color}, {0, 3, 4, Channel::Color}).find("differ"), std::string::npos);
  EXPECT_NE(message({0, 2, 4, Channel::Position}, {0, 2, 4, Channel::Color}).find("differ"), std::string::npos);
  EXPECT_EQ(message({0, 2, 4, Channel::Position}, {2, 2, 4, Channel::Position}), "no throw");
  const PrimvarDesc one{0, 1, 1, Channel::Color};
  EXPECT_THROW(r.apply(0, src.data(), std::span<const PrimvarDesc>(&one, 1), dst.data(), {}), ArgumentError);
}

}  // namespace

// The limit masks have their own instances for 3 and 6 values a vertex (the
// shading surfaces' x, y, height and x, y, height, colour): each channel must
// be the same bits as evaluating it alone (width 1, the general loop), at
// every level (boundary creases, corners, smooth vertices of all valences),
// serial and on 2 threads.
TEST(Primvar, LimitOfThreeAndSixWideEqualsEachChannelAloneBitForBit) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-3, 3);
  int checked = 0;
  for (int trial = 0; trial < 3; ++trial) {
    Mesh m;
    while (m.num_faces() == 0) m = test::random_grid_mesh(rng, 7, 6);
    for (int threads : {1, 2}) {
      RefineOptions o;
      o.scheme = Scheme::CatmullClark;
      o.levels = 2;
      o.threads = threads;
      const Refiner r(m, o);
      for (int width : {3, 6}) {
        for (int k = 0; k <= o.levels; ++k) {
          const int n = r.num_vertices(k);
          std::vector<double> src(static_cast<size_t>(n) * width);
          for (double& x : src) x = u(rng);
          std::vector<double> lim(src.size(), -7.0);
          r.limit(k, Channel::Color, src, lim, width);
          for (int c = 0; c < width; ++c) {
            std::vector<double> one(n), want(n, -7.0), got(n);
            for (int v = 0; v < n; ++v) one[v] = src[static_cast<size_t>(v) * width + c];
            r.limit(k, Channel::Color, one, want, 1);
            for (int v = 0; v < n; ++v) got[v] = lim[static_cast<size_t>(v) * width + c];
            ASSERT_TRUE(same_bits(got, want)) << "width " << width << ", channel " << c << ", level " << k;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 3 * 2 * 3 * (3 + 6));
}
