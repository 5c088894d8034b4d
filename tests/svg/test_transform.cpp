// Transforms: every function of the attribute syntax against its matrix
// written out by hand, composition order, and refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "svg/errors.h"
#include "svg/transform.h"

namespace surf2d::svg {
namespace {

void expect_transform(const Transform& t, const Transform& ref, double tol = 1e-12) {
  EXPECT_NEAR(t.a, ref.a, tol);
  EXPECT_NEAR(t.b, ref.b, tol);
  EXPECT_NEAR(t.c, ref.c, tol);
  EXPECT_NEAR(t.d, ref.d, tol);
  EXPECT_NEAR(t.e, ref.e, tol);
  EXPECT_NEAR(t.f, ref.f, tol);
}

TEST(Transform, EveryFunction) {
  const double r30 = std::numbers::pi / 6;
  expect_transform(parse_transform("matrix(1 2 3 4 5 6)"), {1, 2, 3, 4, 5, 6});
  expect_transform(parse_transform("translate(7)"), {1, 0, 0, 1, 7, 0});
  expect_transform(parse_transform("translate(7, -8)"), {1, 0, 0, 1, 7, -8});
  expect_transform(parse_transform("scale(3)"), {3, 0, 0, 3, 0, 0});
  expect_transform(parse_transform("scale(3 -2)"), {3, 0, 0, -2, 0, 0});
  expect_transform(parse_transform("rotate(30)"), {std::cos(r30), std::sin(r30), -std::sin(r30), std::cos(r30), 0, 0});
  // rotate(a cx cy) = translate(cx cy) rotate(a) translate(-cx -cy).
  const Transform rc = parse_transform("rotate(90 10 20)");
  const Vec2 q = rc.apply({10, 25});  // 5 below the centre -> 5 left of it (clockwise on screen)
  EXPECT_NEAR(q.x, 5, 1e-12);
  EXPECT_NEAR(q.y, 20, 1e-12);
  const Vec2 centre = rc.apply({10, 20});
  EXPECT_EQ(centre.x, 10);
  EXPECT_EQ(centre.y, 20);
  expect_transform(parse_transform("skewX(30)"), {1, 0, std::tan(r30), 1, 0, 0});
  expect_transform(parse_transform("skewY(30)"), {1, std::tan(r30), 0, 1, 0, 0});
  // Multiples of 90 degrees are exact.
  EXPECT_EQ(parse_transform("rotate(-90)"), (Transform{0, -1, 1, 0, 0, 0}));
}

TEST(Transform, ListsApplyRightToLeft) {
  // translate(10) scale(2): scale first.
  const Transform t = parse_transform("translate(10,0) scale(2)");
  const Vec2 p = t.apply({1, 1});
  EXPECT_EQ(p.x, 12);
  EXPECT_EQ(p.y, 2);
  const Transform u = parse_transform("scale(2) translate(10,0)");
  EXPECT_EQ(u.apply({1, 1}).x, 22);
  // Separators: commas, blanks, none at all.
  EXPECT_EQ(parse_transform("translate(1,2)scale(3)"), parse_transform("translate(1 2) , scale(3)"));
  EXPECT_EQ(parse_transform("  "), Transform{});
  EXPECT_EQ(parse_transform(""), Transform{});
  EXPECT_EQ(parse_transform("translate( -1e1 , +.5 )").e, -10);
}

TEST(Transform, InverseAndScales) {
  const Transform t = parse_transform("translate(3 4) rotate(33) scale(2 5) skewX(10)");
  const Transform i = t.inverse();
  const Vec2 p{7, -3};
  const Vec2 back = i.apply(t.apply(p));
  EXPECT_NEAR(back.x, p.x, 1e-12);
  EXPECT_NEAR(back.y, p.y, 1e-12);
  EXPECT_NEAR(parse_transform("scale(2 8)").mean_scale(), 4, 1e-12);
  EXPECT_NEAR(parse_transform("rotate(20) scale(2 8)").max_scale(), 8, 1e-12);
  EXPECT_THROW(parse_transform("scale(0)").inverse(), ArgumentError);
}

TEST(Transform, MalformedIsRefused) {
  for (const char* bad : {"translate", "translate(", "translate(1 2 3)", "matrix(1 2 3)", "rotate(1 2)",
                          "skewX()", "scale(1,,2)", "shear(1)", "translate(1) x", "translate(1e999)",
                          "translate(1)(2)"}) {
    EXPECT_THROW(parse_transform(bad), SyntaxError) << bad;
  }
  try {
    parse_transform("translate(1) rotat(3)");
    FAIL();
  } catch (const SyntaxError& e) {
    EXPECT_NE(std::string(e.what()).find("character 14"), std::string::npos) << e.what();
    EXPECT_EQ(e.position(), 13u);
  }
}

}  // namespace
}  // namespace surf2d::svg
