#include <gtest/gtest.h>

#include "core/errors.h"
#include "gradmesh/rasterize.h"
#include "gradmesh/view.h"
#include "tests/meshes/refined.h"

namespace surf2d {
namespace {

TEST(View, PixelCentresMapWithYDown) {
  const View v{-1, 2, 3, 6};  // 4 x 4 mesh units
  const Vec2 c00 = pixel_center(v, 4, 8, 0, 0);
  EXPECT_DOUBLE_EQ(c00.x, -0.5);
  EXPECT_DOUBLE_EQ(c00.y, 2.25);
  const Vec2 c = pixel_center(v, 4, 8, 1, 3);
  EXPECT_DOUBLE_EQ(c.x, -1 + 1.5 * 1.0);
  EXPECT_DOUBLE_EQ(c.y, 2 + 3.5 * 0.5);
  const Vec2 last = pixel_center(v, 4, 8, 3, 7);
  EXPECT_DOUBLE_EQ(last.x, 2.5);
  EXPECT_DOUBLE_EQ(last.y, 5.75);
  // to_pixel is the continuous inverse: centres land on (col + 1/2, row + 1/2).
  const Vec2 p = to_pixel(v, 4, 8, c);
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, 3.5);
}

TEST(View, RasterRowsGrowDownwards) {
  // A rectangle in the top quarter of the view (small y) fills the top rows.
  const RefinedMesh m = test::rectangle(0, 0, 4, 1);
  RasterOptions o;
  o.view = {0, 0, 4, 4};
  o.width = 4, o.height = 4;
  const Image img = rasterize(m, o);
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(img.at(c, 0)[3], 1.0f);
    for (int r = 1; r < 4; ++r) EXPECT_EQ(img.at(c, r)[3], 0.0f);
  }
}

TEST(View, DefaultViewIsBoundingBoxPlusFivePercent) {
  Mesh m;
  m.add_vertex({0, 0}, {0, 0, 0});
  m.add_vertex({10, 0}, {0, 0, 0});
  m.add_vertex({10, 20}, {0, 0, 0});
  m.add_vertex({0, 20}, {0, 0, 0});
  m.add_face({0, 1, 2, 3});
  const View v = default_view(m);
  EXPECT_DOUBLE_EQ(v.x0, -0.5);
  EXPECT_DOUBLE_EQ(v.x1, 10.5);
  EXPECT_DOUBLE_EQ(v.y0, -1.0);
  EXPECT_DOUBLE_EQ(v.y1, 21.0);
  EXPECT_THROW(default_view(Mesh{}), ArgumentError);
}

TEST(View, DegenerateBoxStillGivesANonEmptyView) {
  Box2 b;
  b.add({1, 2});
  b.add({5, 2});  // zero height
  const View v = view_of_box(b);
  EXPECT_LT(v.y0, 2);
  EXPECT_GT(v.y1, 2);
  EXPECT_NO_THROW(validate_view(v));
}

TEST(View, MissingSideFollowsAspect) {
  const View v{0, 0, 200, 100};
  EXPECT_EQ(resolve_size(v, 400, std::nullopt), (ImageSize{400, 200}));
  EXPECT_EQ(resolve_size(v, std::nullopt, 50), (ImageSize{100, 50}));
  EXPECT_EQ(resolve_size(v, std::nullopt, std::nullopt), (ImageSize{kDefaultImageSide, kDefaultImageSide / 2}));
  EXPECT_EQ(resolve_size(View{0, 0, 1, 3}, std::nullopt, std::nullopt), (ImageSize{341, 1024}));
  EXPECT_EQ(resolve_size(v, 7, 9), (ImageSize{7, 9}));
  EXPECT_EQ(resolve_size(View{0, 0, 1000, 1}, 10, std::nullopt), (ImageSize{10, 1}));  // at least 1
}

TEST(View, ValidationNamesTheNumbers) {
  try {
    validate_size(0, 10);
    FAIL() << "no throw";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("0 x 10"), std::string::npos) << e.what();
  }
  EXPECT_THROW(validate_size(40000, 10), ArgumentError);
  EXPECT_THROW(validate_size(32768, 16384), ArgumentError);  // 2^29 pixels
  EXPECT_NO_THROW(validate_size(32768, 8192));
  EXPECT_THROW(validate_view(View{1, 0, 1, 1}), ArgumentError);
  EXPECT_THROW(validate_view(View{0, 0, 1, std::nan("")}), ArgumentError);
  EXPECT_THROW(validate_view(View{0, 0, INFINITY, 1}), ArgumentError);
  try {
    validate_view(View{2, 0, 1, 1});
    FAIL() << "no throw";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("x0 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(resolve_size(View{0, 0, 1, 1}, -3, std::nullopt), ArgumentError);
  EXPECT_THROW(resolve_size(View{0, 0, 1e9, 1}, std::nullopt, 100), ArgumentError);  // width would be 1e11
}

}  // namespace
}  // namespace surf2d
