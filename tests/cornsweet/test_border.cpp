// The photo border is no shape (issue 15): a straight step edge that leaves
// the photo at a slant is enhanced right up to the border on both sides, as
// in its middle (no unprofiled wedge between the curve's end ray and the
// border, no profile squeezed against it), and still no pixel across the
// edge changes. And the extension itself: only ends that leave the photo,
// along their tangent, never crossing another curve.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "cornsweet/cornsweet.h"
#include "tests/cornsweet/synthetic.h"

using namespace surf2d;
using namespace surf2d::cornsweet;

namespace {

// The edge y = 60 + (x - 180) tan 30 degrees across a 360 x 120 photo: it
// leaves through the top border at x = 76 and the bottom one at x = 284,
// 30 degrees to both (the wedge between a perpendicular end ray and the
// border would be 60 degrees wide).
constexpr int kW = 360, kH = 120;
const double kTan = std::tan(M_PI / 6), kCos = std::cos(M_PI / 6);

// Signed distance of a pixel centre from the edge, > 0 below it (bright side).
double signed_distance(int x, int y) { return ((y + 0.5) - (60 + (x + 0.5 - 180) * kTan)) * kCos; }

photo::Photo slanted_step() {
  return test::synthetic(kW, kH, [](double x, double y) { return y < 60 + (x - 180) * kTan ? 0.3 : 0.6; });
}

struct Profile {
  std::map<int, double> middle;                  // mean D per distance bin, rows 50..69
  std::map<int, double> near_top, near_bottom;  // mean D per bin, the 3 rows at each border
};

// The mean D per 1 px distance bin (3..14 px from the edge, outside the
// anti-aliased band) of the middle rows and of the rows at each border.
Profile profile_of(const Result& r) {
  Profile p;
  std::map<int, int> n[3];
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double d = signed_distance(x, y);
      if (std::abs(d) < 3 || std::abs(d) >= 15) continue;
      const int bin = static_cast<int>(std::floor(d));
      const int k = (y >= 50 && y < 70) ? 0 : y < 3 ? 1 : y >= kH - 3 ? 2 : -1;
      if (k < 0) continue;
      std::map<int, double>& m = k == 0 ? p.middle : k == 1 ? p.near_top : p.near_bottom;
      m[bin] += r.depth.D.at(x, y);
      ++n[k][bin];
    }
  for (int k = 0; k < 3; ++k) {
    std::map<int, double>& m = k == 0 ? p.middle : k == 1 ? p.near_top : p.near_bottom;
    for (auto& [bin, v] : m) v /= n[k][bin];
  }
  return p;
}

Options with_extent(double sigma) {
  Options o;
  o.surface.extent = sigma;
  return o;
}

}  // namespace

TEST(Border, SlantedEdgeIsEnhancedUpToTheBorderOnBothSides) {
  const photo::Photo p = slanted_step();
  for (double sigma : {40.0, HUGE_VAL}) {
    const Result r = enhance(p, with_extent(sigma));
    ASSERT_EQ(r.curves.curves.size(), 1u);
    const Profile pr = profile_of(r);
    ASSERT_EQ(pr.middle.size(), 24u);  // bins -15..-4 and 3..14
    for (const auto& [bin, mid] : pr.middle) {
      // the middle is a Cornsweet profile: darker above, brighter below
      EXPECT_TRUE(bin < 0 ? mid < -0.02 : mid > 0.02) << sigma << " bin " << bin << " " << mid;
      // at both borders, on both sides of the edge, the enhancement is the
      // middle's (the wedge had none on one side; the other side's rays, cut
      // by the border, squeezed it to a fraction)
      for (const auto* border : {&pr.near_top, &pr.near_bottom}) {
        ASSERT_TRUE(border->count(bin)) << bin;
        const double at = border->at(bin);
        EXPECT_GT(at / mid, 0.8) << "sigma " << sigma << " bin " << bin << ": " << at << " vs " << mid;
        EXPECT_LT(at / mid, 1.2) << "sigma " << sigma << " bin " << bin << ": " << at << " vs " << mid;
      }
    }
  }
}

TEST(Border, NoPixelAcrossTheSlantedEdgeIsChangedNorLeftUnpainted) {
  const photo::Photo p = slanted_step();
  for (double sigma : {40.0, HUGE_VAL}) {
    const Result r = enhance(p, with_extent(sigma));
    long long across = 0, holes = 0, beyond = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const double d = signed_distance(x, y);
        const float D = r.depth.D.at(x, y);
        if (std::abs(d) <= 2) continue;  // the anti-aliased band
        if ((d < 0 && D > 0) || (d > 0 && D < 0)) ++across;
        if (std::abs(d) <= 20 && D == 0) ++holes;
        // beyond a finite extent the photo is untouched, at the border too
        if (std::abs(d) > sigma + 1.5)
          for (int c = 0; c < 3; ++c) beyond += r.output.pixel(x, y)[c] != p.pixel(x, y)[c];
      }
    EXPECT_EQ(across, 0) << sigma;
    EXPECT_EQ(holes, 0) << sigma;
    EXPECT_EQ(beyond, 0) << sigma;
  }
}

namespace {

FittedCurve line_curve(Vec2 a, Vec2 b, int points) {
  FittedCurve fc;
  for (int i = 0; i < points; ++i) {
    const double t = double(i) / (points - 1);
    fc.curve.points.push_back({std::round((a.x + t * (b.x - a.x)) * 256) / 256, std::round((a.y + t * (b.y - a.y)) * 256) / 256});
    fc.curve.corner.push_back(false);
  }
  fc.chain = 0;
  return fc;
}

offset::Drawing drawing_of(const std::vector<FittedCurve>& curves, int w, int h, double margin) {
  Signs signs(curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c)
    for (int s = 0; s < 2; ++s) signs[c][s].assign(curves[c].curve.points.size(), s == 0 ? 1 : -1);
  SurfaceOptions so;
  so.border_margin = margin;
  return make_drawing(curves, signs, w, h, so);
}

}  // namespace

TEST(Border, OnlyEndsLeavingThePhotoAreExtendedAlongTheirTangent) {
  // from the middle down through the bottom border at 30 degrees to it (its
  // last pixels lost, as detectors do: ends 3 px inside); a curve along the
  // top border; one down along the left border turning into the photo
  std::vector<FittedCurve> cs;
  cs.push_back(line_curve({100, 60}, {100 + 57 * std::sqrt(3.0), 117}, 6));
  cs.push_back(line_curve({40, 2}, {160, 2}, 6));
  FittedCurve back = line_curve({1.5, 10}, {1.5, 40}, 3);
  back.curve.points.push_back({4, 50});  // down along the left border, then turning into the photo
  back.curve.corner.push_back(false);
  cs.push_back(back);
  const offset::Drawing d = drawing_of(cs, 300, 120, 50);
  EXPECT_EQ(d.domain.x0, -50);
  EXPECT_EQ(d.domain.y1, 170);
  ASSERT_EQ(d.curves.size(), 3u);
  // the slanted curve: its first point stays, the last goes on to the domain's edge along the line
  const auto& a = d.curves[0].curve.points;
  ASSERT_GT(a.size(), 6u);
  EXPECT_EQ(a.front(), cs[0].curve.points.front());
  EXPECT_NEAR(a.back().y, 170 - 0.25, 1.0 / 256);
  const Vec2 dir = normalized(cs[0].curve.points.back() - cs[0].curve.points.front());
  for (const Vec2& q : a) EXPECT_LT(std::abs(cross(dir, q - a.front())), 0.01) << q.x << "," << q.y;
  // its extension's extents fall towards its end; the photo's part keeps sigma (inf)
  const auto& at = d.curves[0].attributes[0];
  EXPECT_EQ(at.front().extent, 0);  // the free end inside the photo fades
  for (std::size_t i = 1; i < cs[0].curve.points.size(); ++i) EXPECT_TRUE(std::isinf(at[i].extent));
  EXPECT_EQ(at.back().extent, 1);
  for (std::size_t i = cs[0].curve.points.size(); i < a.size(); ++i) EXPECT_EQ(at[i].height, 1);
  // the other two are not extended: along the border, and pointing back into the photo
  EXPECT_EQ(d.curves[1].curve.points.size(), 6u);
  EXPECT_EQ(d.curves[2].curve.points.size(), 4u);
  offset::validate_drawing(d);
  // no margin: nothing extended, the domain is the photo
  const offset::Drawing d0 = drawing_of(cs, 300, 120, 0);
  EXPECT_EQ(d0.curves[0].curve.points.size(), 6u);
  EXPECT_EQ(d0.domain.x0, 0);
  EXPECT_EQ(d0.domain.x1, 300);
}

TEST(Border, ExtensionsThatWouldCrossAreShortenedOrDropped) {
  // two curves leaving through the bottom border converging: their full
  // extensions would cross 40 px below the photo
  std::vector<FittedCurve> cs;
  cs.push_back(line_curve({100, 40}, {140, 118}, 5));
  cs.push_back(line_curve({220, 40}, {180, 118}, 5));
  const offset::Drawing d = drawing_of(cs, 320, 120, 100);
  EXPECT_TRUE(offset::find_crossings(d, 16).empty());
  offset::validate_drawing(d);
  // each extended, but not as far as the domain's edge (y = 219.75)
  for (const auto& dc : d.curves) {
    EXPECT_GT(dc.curve.points.size(), 5u);
    EXPECT_GT(dc.curve.points.back().y, 120);
    EXPECT_LT(dc.curve.points.back().y, 160);
  }
  EXPECT_NO_THROW(control_meshes(d, SurfaceOptions{}));
}
