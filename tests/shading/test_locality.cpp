// Locality: changing one curve's attribute changes no pixel farther than its
// extent plus one pixel, meshes are not rebuilt for heights, shapes and
// colours, and the incremental picture equals a fresh render bit for bit.
#include <gtest/gtest.h>

#include <cmath>

#include "shading/curve_geometry.h"
#include "util.h"

namespace surf2d::shading {
namespace {

const char* kScene = R"({"domain": [0, 0, 300, 200],
  "curves": [
    {"name": "page", "role": "outline", "closed": true, "points": [{"x":0,"y":0,"corner":true},{"x":300,"y":0,"corner":true},{"x":300,"y":200,"corner":true},{"x":0,"y":200,"corner":true}]},
    {"name": "ball", "closed": true, "right": {"enabled": false}, "extent": 30, "height": -20,
     "points": [[60,60],[120,60],[120,140],[60,140]]},
    {"name": "stroke", "extent": 12, "height": 25, "points": [[160,50],[200,40],[240,60],[270,45]]},
    {"name": "low", "extent": 15, "height": 15, "kind": "slope", "points": [[160,150],[210,170],[260,150]]}],
  "regions": [{"fill": "#6080a0", "boundary": "page"}, {"fill": "#d0a060", "boundary": "ball"}]})";

double distance_to_polygon(Vec2 p, const std::vector<Vec2>& q, bool closed) {
  double best = INFINITY;
  const size_t n = q.size();
  for (size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
    const Vec2 a = q[i], b = q[(i + 1) % n], d = b - a;
    const double t = std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0);
    best = std::min(best, norm(p - (a + t * d)));
  }
  return best;
}

TEST(Locality, AttributeEditChangesOnlyPixelsWithinTheExtent) {
  auto s = test::scene(test::drawing(kScene), 0, 0, 300, 200);
  const Image before = s->render();
  const int curve = 2;  // "stroke"
  const auto& c = s->drawing().layers[0].curves.curves[curve];
  for (int side = 0; side < 2; ++side)
    for (size_t i = 0; i < c.curve.points.size(); ++i) {
      offset::SideAttributes a = s->drawing().layers[0].curves.curves[curve].attributes[side][i];
      a.height = side == 0 ? -30 : 5;
      a.beta2 = 0.3;
      s->set_attributes(0, curve, side, static_cast<int>(i), a);
    }
  const Image& after = s->render();
  EXPECT_EQ(s->stats().layers_meshed, 0);  // no re-meshing
  EXPECT_LE(s->stats().surfaces_updated, 2);
  // Distances from the curve as drawn (the subdivision curve the surfaces
  // follow; its corners are cut like the meshes' outer rows).
  const std::vector<Vec2> pts = limit_polyline(c.curve, 6);
  int changed = 0;
  for (int r = 0; r < before.height; ++r)
    for (int col = 0; col < before.width; ++col) {
      const auto x = before.at(col, r), y = after.at(col, r);
      if (x == y) continue;
      ++changed;
      const Vec2 centre = pixel_center(s->view(), s->width(), s->height(), col, r);
      EXPECT_LE(distance_to_polygon(centre, pts, false), 12 + 1.0) << "pixel " << col << "," << r;
    }
  EXPECT_GT(changed, 500);  // the edit did something
  // A fresh render of the edited drawing gives the same bits.
  auto fresh = test::scene(s->drawing(), 0, 0, 300, 200);
  const Image& f = fresh->render();
  EXPECT_EQ(f.pixels, after.pixels);
}

TEST(Locality, ExtentEditRemeshesAndColourEditDoesNot) {
  auto s = test::scene(test::drawing(kScene), 0, 0, 300, 200);
  offset::SideAttributes a = s->drawing().layers[0].curves.curves[3].attributes[0][1];
  a.color = {1, 0, 0};
  s->set_attributes(0, 3, 0, 1, a);
  s->render();
  EXPECT_EQ(s->stats().layers_meshed, 0);
  a.extent = 25;
  s->set_attributes(0, 3, 0, 1, a);
  const Image& after = s->render();
  EXPECT_EQ(s->stats().layers_meshed, 1);
  auto fresh = test::scene(s->drawing(), 0, 0, 300, 200);
  EXPECT_EQ(fresh->render().pixels, after.pixels);
}

TEST(Locality, RegionFillEditKeepsTheMeshes) {
  auto s = test::scene(test::drawing(kScene), 0, 0, 300, 200);
  s->set_region_fill(0, 1, {0.2f, 0.6f, 0.3f}, 1.0);
  const Image& after = s->render();
  EXPECT_EQ(s->stats().layers_meshed, 0);
  auto fresh = test::scene(s->drawing(), 0, 0, 300, 200);
  EXPECT_EQ(fresh->render().pixels, after.pixels);
}

TEST(Locality, SerialEqualsParallel) {
  SceneOptions o;
  o.serial = true;
  Scene a(test::drawing(kScene), o);
  a.set_view({0, 0, 300, 200}, 300, 200);
  auto b = test::scene(test::drawing(kScene), 0, 0, 300, 200);
  EXPECT_EQ(a.render().pixels, b->render().pixels);
}

}  // namespace
}  // namespace surf2d::shading
