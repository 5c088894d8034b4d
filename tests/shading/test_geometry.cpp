// Curve geometry: the outlines regions are filled inside are the curves the
// surfaces' edges follow (same points at the same level), open ends and
// tagged corners stay fixed, the phantom-point form of the limit curve, and
// the region index answers like the plain painting.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shading/curve_geometry.h"
#include "shading/fit.h"
#include "core/geometry.h"
#include "shading/regions.h"
#include "util.h"

namespace surf2d::shading {
namespace {

TEST(CurveGeometry, SurfaceEdgeIsTheOutlinePolyline) {
  // A boundary curve with a tagged corner: the surface's boundary vertices
  // along row 1 are exactly the outline's points at the surface's level.
  for (int levels : {2, 3}) {
    const auto s = test::scene(test::drawing(R"({"domain": [0, 0, 300, 200], "curves": [
        {"name": "c", "right": {"enabled": false}, "left": {"extent": 30, "height": 10},
         "points": [[20, 60], [90, 40], {"x": 150, "y": 90, "corner": true}, [220, 60], [280, 100]]}]})"),
                               0, 0, 300, 200, levels, false);
    const Surface& surf = s->surfaces(0).at(0);
    const auto& curve = s->drawing().layers[0].curves.curves[0].curve;
    const std::vector<Vec2> outline = limit_polyline(curve, surf.levels());
    // Every outline point is a vertex of the refined surface (its boundary).
    for (Vec2 p : outline) {
      double best = INFINITY;
      for (Vec2 q : surf.positions()) best = std::min(best, norm(p - q));
      EXPECT_LT(best, 1e-9) << "level " << levels << " point " << p.x << "," << p.y;
    }
    // The corner and the ends stay where they are.
    for (Vec2 fixed : {Vec2{20, 60}, Vec2{150, 90}, Vec2{280, 100}}) {
      double best = INFINITY;
      for (Vec2 q : outline) best = std::min(best, norm(fixed - q));
      EXPECT_EQ(best, 0.0);
    }
  }
}

TEST(CurveGeometry, LimitCurveIsThePhantomPointBSpline) {
  offset::Curve c;
  c.points = {{0, 0}, {10, 20}, {30, 25}, {50, 0}, {70, 10}};
  c.corner.assign(5, false);
  const std::vector<Vec2> p = limit_polyline(c, 6);
  ASSERT_EQ(p.size(), 4u * 64 + 1);
  for (int k = 0; k < static_cast<int>(p.size()); ++k) {
    const Vec2 q = subdivision_curve_point(c.points, false, k / 64.0);
    EXPECT_NEAR(p[k].x, q.x, 1e-9);
    EXPECT_NEAR(p[k].y, q.y, 1e-9);
  }
  // Closed, no corner: the periodic B-spline.
  c.closed = true;
  const std::vector<Vec2> r = limit_polyline(c, 5);
  ASSERT_EQ(r.size(), 5u * 32);
  for (int k = 0; k < static_cast<int>(r.size()); ++k) {
    const Vec2 q = subdivision_curve_point(c.points, true, k / 32.0);
    EXPECT_NEAR(r[k].x, q.x, 1e-9);
    EXPECT_NEAR(r[k].y, q.y, 1e-9);
  }
}

TEST(CurveGeometry, FitMeetsItsTolerance) {
  // A circle of four arcs (periodic fit) and an S of two cubics (open fit).
  const svg::Path circle = svg::ellipse_path(100, 100, 60, 40);
  for (double tol : {0.5, 0.05, 0.005}) {
    FitOptions o;
    o.tolerance = tol;
    const FitResult f = fit_subdivision_curve(circle.subpaths[0].segments, true, o);
    EXPECT_TRUE(f.converged);
    EXPECT_LE(f.error, tol);
    // Independent check: the fitted curve against the ellipse's equation.
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {
      const Vec2 q = subdivision_curve_point(f.points, true, f.points.size() * k / 2000.0);
      const double e = std::hypot((q.x - 100) / 60, (q.y - 100) / 40);
      worst = std::max(worst, std::fabs(e - 1) * 40);  // distance >= |e - 1| * min radius
    }
    EXPECT_LE(worst, tol * 1.6 + 60 * svg::kArcRelativeError) << tol;
  }
  const svg::Path s = svg::parse_path_data("M 0 0 C 30 -40 60 -40 90 0 S 150 40 180 0");
  FitOptions o;
  o.tolerance = 0.01;
  const FitResult f = fit_subdivision_curve(s.subpaths[0].segments, false, o);
  EXPECT_LE(f.error, 0.01);
  EXPECT_EQ(f.points.front(), (Vec2{0, 0}));
  EXPECT_EQ(f.points.back(), (Vec2{180, 0}));
  // A straight path is two points.
  EXPECT_EQ(fit_subdivision_curve(svg::parse_path_data("M 0 0 L 5 5 L 10 10").subpaths[0].segments, false, o).points.size(), 2u);
}

TEST(RegionIndex, AnswersLikeThePainting) {
  Layer layer;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 40; ++k) {
    offset::DrawingCurve c;
    c.curve.closed = true;
    const double cx = 200 * u(rng), cy = 200 * u(rng), r = 10 + 40 * u(rng);
    for (int i = 0; i < 6; ++i) c.curve.points.push_back({cx + r * std::cos(i), cy + r * std::sin(i) * (0.5 + u(rng))});
    c.curve.corner.assign(6, false);
    layer.curves.curves.push_back(c);
    layer.roles.push_back(CurveRole::Outline);
    Region g;
    g.fill = {static_cast<float>(u(rng)), static_cast<float>(u(rng)), static_cast<float>(u(rng))};
    g.opacity = k % 3 == 0 ? 0.5 : 1.0;
    g.boundary = {CurveRef{k, false}};
    layer.regions.push_back(g);
  }
  const auto outlines = region_outlines(layer, std::vector<int>(40, 3));
  const RegionIndex index(outlines);
  const std::optional<Color3> bg = Color3{0.1f, 0.2f, 0.3f};
  for (int k = 0; k < 3000; ++k) {
    const Vec2 p{260 * u(rng) - 30, 260 * u(rng) - 30};
    const auto a = flat_color_at(bg, outlines, p), b = index.color_at(bg, outlines, p);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(*a, *b) << p.x << "," << p.y;
    EXPECT_FALSE(index.color_at(std::nullopt, outlines, {-50, -50}).has_value());
  }
}

TEST(RegionOutline, SlabIndexAnswersLikeEveryEdge) {
  // contains() over the edges of p's slab against point_in_polygon() of every
  // loop: wavy outlines with holes, points on vertex heights, on edges, on the
  // box's border and outside, and loops of 1, 2 and 3 points.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 30; ++trial) {
    RegionOutline o;
    const int loops = 1 + trial % 3;
    for (int k = 0; k < loops; ++k) {
      const int n = trial < 3 ? trial + 1 : 5 + static_cast<int>(300 * u(rng));
      const double r = 50.0 / (k + 1), cx = 100 + 5 * k, cy = 100;
      std::vector<Vec2> l;
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n, w = r * (0.6 + 0.4 * std::sin(7 * a + trial));
        l.push_back({cx + w * std::cos(a), cy + w * std::sin(a)});
      }
      if (k == 0 && trial % 4 == 1) l.push_back({l[0].x + 3, l[0].y});  // a horizontal edge
      o.loops.push_back(l);
    }
    for (const auto& l : o.loops)
      for (Vec2 p : l) o.box.add(p);
    RegionOutline plain = o;
    o.index_edges();
    ASSERT_EQ(o.slabs.size(), o.loops.size());
    for (int k = 0; k < 4000; ++k) {
      Vec2 p{40 + 120 * u(rng), 40 + 120 * u(rng)};
      const auto& l = o.loops[k % o.loops.size()];
      const Vec2 v = l[k % l.size()], w = l[(k + 1) % l.size()];
      if (k % 4 == 1) p.y = v.y;                             // a vertex's height
      if (k % 4 == 2) p = v + 0.5 * (w - v);                 // on an edge
      if (k % 4 == 3) p = k % 8 == 3 ? Vec2{o.box.x0, p.y} : Vec2{p.x, o.box.y1};  // the box's border
      bool ref = false;
      for (const auto& loop : plain.loops) ref ^= point_in_polygon(p, loop);
      ref = ref && !(p.x < o.box.x0 || p.x > o.box.x1 || p.y < o.box.y0 || p.y > o.box.y1);
      EXPECT_EQ(o.contains(p), ref) << "trial " << trial << " point " << p.x << "," << p.y;
      EXPECT_EQ(plain.contains(p), ref);
    }
  }
}

}  // namespace
}  // namespace surf2d::shading
