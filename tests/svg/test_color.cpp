// Colours and paints: every syntax of CSS colours SVG files carry.
#include <gtest/gtest.h>

#include "svg/color.h"
#include "svg/css.h"
#include "svg/errors.h"
#include "svg/length.h"

namespace surf2d::svg {
namespace {

void expect_rgb(std::string_view text, float r, float g, float b, float a = 1) {
  const auto c = parse_color(text);
  ASSERT_TRUE(c.has_value()) << text;
  EXPECT_NEAR(c->rgb[0], r, 1e-6) << text;
  EXPECT_NEAR(c->rgb[1], g, 1e-6) << text;
  EXPECT_NEAR(c->rgb[2], b, 1e-6) << text;
  EXPECT_NEAR(c->alpha, a, 1e-6) << text;
}

TEST(Color, HexForms) {
  expect_rgb("#f80", 1, 0x88 / 255.f, 0);
  expect_rgb("#FF8800", 1, 0x88 / 255.f, 0);
  expect_rgb("#ff880080", 1, 0x88 / 255.f, 0, 0x80 / 255.f);
  expect_rgb("#f808", 1, 0x88 / 255.f, 0, 0x88 / 255.f);
  expect_rgb("  #000000  ", 0, 0, 0);
  for (const char* bad : {"#", "#ff", "#fffff", "#ggg", "#1234567"}) EXPECT_FALSE(parse_color(bad)) << bad;
}

TEST(Color, Functions) {
  expect_rgb("rgb(255, 128, 0)", 1, 128 / 255.f, 0);
  expect_rgb("rgb(100%, 50%, 0%)", 1, 0.5f, 0);
  expect_rgb("rgba(255,0,0,0.25)", 1, 0, 0, 0.25f);
  expect_rgb("rgb(255 0 0 / 50%)", 1, 0, 0, 0.5f);
  expect_rgb("RGB(300, -5, 0)", 1, 0, 0);  // clamped as CSS does
  expect_rgb("hsl(120, 100%, 50%)", 0, 1, 0);
  expect_rgb("hsl(0.5turn 100% 50%)", 0, 1, 1);
  expect_rgb("hsla(240, 100%, 25%, 0.5)", 0, 0, 0.5f, 0.5f);
  for (const char* bad : {"rgb(1,2)", "rgb(1,2,3,4,5)", "rgb(1px,2,3)", "rgb(1,2,3", "cmyk(1,2,3,4)", "hsl(1,2,3,x)"})
    EXPECT_FALSE(parse_color(bad)) << bad;
}

TEST(Color, NamedColoursOfCss4) {
  EXPECT_EQ(named_color_count(), 148);
  expect_rgb("red", 1, 0, 0);
  expect_rgb("RebeccaPurple", 0x66 / 255.f, 0x33 / 255.f, 0x99 / 255.f);
  expect_rgb("lightgoldenrodyellow", 0xfa / 255.f, 0xfa / 255.f, 0xd2 / 255.f);
  expect_rgb("aliceblue", 0xf0 / 255.f, 0xf8 / 255.f, 1);
  expect_rgb("yellowgreen", 0x9a / 255.f, 0xcd / 255.f, 0x32 / 255.f);
  expect_rgb("grey", 0.5019608f, 0.5019608f, 0.5019608f);
  expect_rgb("transparent", 0, 0, 0, 0);
  expect_rgb("#ff0000 icc-color(acmecmyk, 0.11, 0.48, 0.83, 0.00)", 1, 0, 0);
  EXPECT_FALSE(parse_color("reddish"));
  EXPECT_FALSE(parse_color("none"));
  EXPECT_FALSE(parse_color("currentColor"));
}

TEST(Paint, Kinds) {
  EXPECT_EQ(parse_paint("none")->kind, Paint::Kind::None);
  EXPECT_EQ(parse_paint("currentColor")->kind, Paint::Kind::CurrentColor);
  const auto p = parse_paint("url(#grad1) #00ff00");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, Paint::Kind::Url);
  EXPECT_EQ(p->url, "grad1");
  ASSERT_TRUE(p->fallback);
  EXPECT_EQ(p->fallback->rgb[1], 1.f);
  EXPECT_TRUE(parse_paint("url('#m') none")->fallback_none);
  EXPECT_EQ(parse_paint("blue")->color[2], 1.f);
  EXPECT_FALSE(parse_paint("url(grad)"));
  EXPECT_FALSE(parse_paint("url(#g) bogus"));
  EXPECT_FALSE(parse_paint("bogus"));
}

TEST(Length, Units) {
  EXPECT_DOUBLE_EQ(parse_length("12")->to_user(), 12);
  EXPECT_DOUBLE_EQ(parse_length("1in")->to_user(), 96);
  EXPECT_DOUBLE_EQ(parse_length("25.4mm")->to_user(), 96);
  EXPECT_DOUBLE_EQ(parse_length("2.54cm")->to_user(), 96);
  EXPECT_DOUBLE_EQ(parse_length("72pt")->to_user(), 96);
  EXPECT_DOUBLE_EQ(parse_length("6pc")->to_user(), 96);
  EXPECT_DOUBLE_EQ(parse_length("1PX")->to_user(), 1);
  EXPECT_DOUBLE_EQ(parse_length("50%")->to_user(300), 150);
  EXPECT_DOUBLE_EQ(parse_length("4Q")->to_user(), 96 / 25.4);
  for (const char* bad : {"", "px", "12 px", "1e999", "1.2.3", "12furlongs"}) EXPECT_FALSE(parse_length(bad)) << bad;
}

TEST(Css, Declarations) {
  const auto d = parse_declarations(" fill : red ; stroke:url(#a;b) ;;opacity: .5 !important");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0], (Declaration{"fill", "red", false}));
  EXPECT_EQ(d[1].value, "url(#a;b)");  // ';' inside parentheses
  EXPECT_TRUE(d[2].important);
  EXPECT_EQ(d[2].value, ".5");
  EXPECT_THROW(parse_declarations("fill red"), SyntaxError);
  EXPECT_THROW(parse_declarations("fill:"), SyntaxError);
}

TEST(Css, SheetSelectorsAndSpecificity) {
  StyleSheet sheet;
  Warnings w;
  sheet.add("/* Illustrator */ .st0{fill:#FF0000;} path{fill:blue} #x{fill:green} path.st0{stroke:black}"
            " g > path {fill:pink} @media print { path { fill: gray } } a:hover{fill:red}",
            "t.svg:2: <style>", w);
  EXPECT_EQ(w.size(), 3u);  // child combinator, @media, pseudo-class
  const auto m = sheet.match("path", "x", "st0 other", false);
  ASSERT_EQ(m.size(), 4u);
  // Lowest priority first: path (0,0,1), .st0 (0,1,0), path.st0 (0,1,1), #x (1,0,0).
  EXPECT_EQ(m[0]->value, "blue");
  EXPECT_EQ(m[1]->value, "#FF0000");
  EXPECT_EQ(m[2]->property, "stroke");
  EXPECT_EQ(m[3]->value, "green");
  EXPECT_TRUE(sheet.match("rect", "", "st", false).empty());
  EXPECT_THROW(sheet.add(".a{fill:red", "t", w), SyntaxError);
  EXPECT_THROW(sheet.add("/* open", "t", w), SyntaxError);
}

}  // namespace
}  // namespace surf2d::svg
