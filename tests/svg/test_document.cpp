// The document reader: shapes, transforms on elements and groups, the page,
// styles, <use>, <switch>, warnings and strict errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "svg/document.h"

namespace surf2d::svg {
namespace {

std::string svg(const std::string& body, const std::string& root_attrs = R"S(width="200" height="100")S") {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" " + root_attrs +
         ">\n" + body + "\n</svg>\n";
}

std::string error_of(const std::string& text) {
  try {
    parse_svg(text, "t.svg");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

bool has_warning(const Document& d, const std::string& part) {
  for (const auto& w : d.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

TEST(Document, BasicShapesInUserUnits) {
  const Document d = parse_svg(svg(R"S(<rect x="10" y="20" width="30" height="40"/>
<circle cx="50" cy="50" r="10"/>
<ellipse cx="100" cy="50" rx="20" ry="10"/>
<line x1="0" y1="0" x2="10" y2="5"/>
<polyline points="0,0 10,0 10,10"/>
<polygon points="0 0 10 0 10 10"/>
<path d="M 0 0 L 5 5"/>)S"),
                               "t.svg");
  ASSERT_EQ(d.shapes.size(), 7u);
  EXPECT_EQ(d.shapes[0].kind, ShapeKind::Rect);
  const Box2 r = bounds(d.shapes[0].path);
  EXPECT_DOUBLE_EQ(r.x0, 10);
  EXPECT_DOUBLE_EQ(r.y1, 60);
  EXPECT_NEAR(signed_area(d.shapes[1].path.subpaths[0]), std::numbers::pi * 100, 0.1);
  EXPECT_NEAR(signed_area(d.shapes[2].path.subpaths[0]), std::numbers::pi * 200, 0.2);
  EXPECT_FALSE(d.shapes[3].path.subpaths[0].closed);
  EXPECT_FALSE(d.shapes[4].path.subpaths[0].closed);
  EXPECT_TRUE(d.shapes[5].path.subpaths[0].closed);
  EXPECT_EQ(d.shapes[5].path.subpaths[0].segments.size(), 3u);
  EXPECT_EQ(d.shapes[6].line, 8);
  EXPECT_TRUE(d.warnings.empty());
}

TEST(Document, RectCornerRadiiRules) {
  auto radii = [](const std::string& attrs) {
    const Document d = parse_svg(svg("<rect width=\"100\" height=\"40\" " + attrs + "/>"), "t.svg");
    // The outline starts at (rx, 0); the first corner arc ends at (100, ry).
    const auto& sub = d.shapes.at(0).path.subpaths.at(0);
    for (const Cubic& c : sub.segments)
      if (c.source == SegmentSource::Arc && c.p3.x == 100) return std::pair{sub.start.x, c.p3.y};
    return std::pair{-1.0, -1.0};
  };
  EXPECT_EQ(radii("rx=\"10\""), (std::pair{10.0, 10.0}));   // ry = rx
  EXPECT_EQ(radii("ry=\"5\""), (std::pair{5.0, 5.0}));      // rx = ry
  EXPECT_EQ(radii("rx=\"10\" ry=\"5\""), (std::pair{10.0, 5.0}));
  EXPECT_EQ(radii("rx=\"80\" ry=\"30\""), (std::pair{50.0, 20.0}));  // clamped to half the size
}

TEST(Document, ZeroSizesDrawNothingNegativeSizesAreErrors) {
  const Document d = parse_svg(svg(R"S(<rect width="0" height="10"/><circle r="0"/><ellipse rx="0" ry="3"/><path d=""/>)S"), "t.svg");
  EXPECT_TRUE(d.shapes.empty());
  EXPECT_TRUE(d.warnings.empty());
  const std::string e = error_of(svg("<g>\n<rect id=\"r1\" width=\"-5\" height=\"10\"/></g>"));
  EXPECT_NE(e.find("t.svg:3: <rect id=\"r1\"> width: must be >= 0, got -5"), std::string::npos) << e;
  EXPECT_NE(error_of(svg("<circle r=\"-1\"/>")).find("<circle> r: must be >= 0"), std::string::npos);
}

TEST(Document, TransformsOnElementsAndNestedGroups) {
  const Document d = parse_svg(svg(R"S(<g transform="translate(100 0)">
  <g transform="scale(2)">
    <rect x="1" y="2" width="3" height="4" transform="rotate(90)"/>
  </g>
</g>)S"),
                               "t.svg");
  ASSERT_EQ(d.shapes.size(), 1u);
  // CTM = translate(100) scale(2) rotate(90): (x, y) -> (100 - 2y, 2x).
  const Shape& s = d.shapes[0];
  const Vec2 p = s.transform.apply({1, 2});
  EXPECT_NEAR(p.x, 96, 1e-12);
  EXPECT_NEAR(p.y, 2, 1e-12);
  const Box2 b = bounds(s.path);
  EXPECT_NEAR(b.x0, 100 - 2 * 6, 1e-12);
  EXPECT_NEAR(b.x1, 100 - 2 * 2, 1e-12);
  EXPECT_NEAR(b.y0, 2, 1e-12);
  EXPECT_NEAR(b.y1, 8, 1e-12);
  ASSERT_EQ(d.groups.size(), 2u);
  EXPECT_EQ(s.group, 1);
  EXPECT_EQ(d.groups[1].parent, 0);
  EXPECT_DOUBLE_EQ(d.shapes[0].document_stroke_width(), 2);
}

TEST(Document, PageFromViewBoxWidthHeightAndAspect) {
  {
    const Document d = parse_svg(svg("", R"S(width="210mm" height="297mm" viewBox="0 0 210 297")S"), "t.svg");
    EXPECT_DOUBLE_EQ(d.page.x1, 210);
    EXPECT_DOUBLE_EQ(d.page.y1, 297);
    EXPECT_NEAR(d.width, 793.7007874, 1e-6);
    EXPECT_NEAR(d.user_to_viewport.a, 96 / 25.4, 1e-12);
  }
  {  // width only: height from the viewBox's aspect
    const Document d = parse_svg(svg("", R"S(width="400" viewBox="-10 -10 200 100")S"), "t.svg");
    EXPECT_DOUBLE_EQ(d.page.x0, -10);
    EXPECT_DOUBLE_EQ(d.height, 200);
    const Vec2 o = d.user_to_viewport.apply({-10, -10});
    EXPECT_DOUBLE_EQ(o.x, 0);
    EXPECT_DOUBLE_EQ(o.y, 0);
  }
  {  // meet centres the viewBox; none stretches
    const Document d = parse_svg(svg("", R"S(width="300" height="100" viewBox="0 0 100 100")S"), "t.svg");
    EXPECT_DOUBLE_EQ(d.user_to_viewport.a, 1);
    EXPECT_DOUBLE_EQ(d.user_to_viewport.e, 100);
    const Document n =
        parse_svg(svg("", R"S(width="300" height="100" viewBox="0 0 100 100" preserveAspectRatio="none")S"), "t.svg");
    EXPECT_DOUBLE_EQ(n.user_to_viewport.a, 3);
    EXPECT_DOUBLE_EQ(n.user_to_viewport.d, 1);
    const Document s = parse_svg(
        svg("", R"S(width="300" height="100" viewBox="0 0 100 100" preserveAspectRatio="xMinYMax slice")S"), "t.svg");
    EXPECT_DOUBLE_EQ(s.user_to_viewport.a, 3);
    EXPECT_DOUBLE_EQ(s.user_to_viewport.f, -200);
  }
  {  // neither: the shapes' bounding box, with a warning
    const Document d = parse_svg(svg("<rect x=\"5\" y=\"6\" width=\"10\" height=\"20\"/>", ""), "t.svg");
    EXPECT_DOUBLE_EQ(d.page.x0, 5);
    EXPECT_DOUBLE_EQ(d.page.y1, 26);
    EXPECT_TRUE(has_warning(d, "no viewBox and no width and height"));
  }
  EXPECT_NE(error_of(svg("", R"S(viewBox="0 0 0 10")S")).find("viewBox: width and height must be > 0"), std::string::npos);
  EXPECT_NE(error_of(svg("", R"S(viewBox="0 0 10")S")).find("needs 4 numbers"), std::string::npos);
  EXPECT_NE(error_of(svg("", R"S(width="-3" height="4")S")).find("width: must be > 0"), std::string::npos);
  EXPECT_NE(error_of(svg("", R"S(width="3 furlongs" height="4")S")).find("is not a length"), std::string::npos);
}

TEST(Document, PercentagesReferToTheViewport) {
  const Document d = parse_svg(svg(R"S(<rect x="10%" y="50%" width="50%" height="25%"/><circle r="10%"/>)S",
                                   R"S(viewBox="0 0 200 100")S"),
                               "t.svg");
  const Box2 b = bounds(d.shapes.at(0).path);
  EXPECT_DOUBLE_EQ(b.x0, 20);
  EXPECT_DOUBLE_EQ(b.y0, 50);
  EXPECT_DOUBLE_EQ(b.x1, 120);
  EXPECT_DOUBLE_EQ(b.y1, 75);
  const double diag = std::sqrt((200.0 * 200 + 100 * 100) / 2);
  EXPECT_NEAR(bounds(d.shapes.at(1).path).x1, 0.1 * diag, 1e-9);
}

TEST(Document, FillsFromAttributesStyleSheetsAndInheritance) {
  const Document d = parse_svg(svg(R"S(<style>.st0{fill:#FF0000} #b{fill:lime} rect{fill:navy}</style>
<g fill="blue" stroke="black" stroke-width="3" opacity="0.5" color="orange">
  <path d="M0 0 H1 V1 Z"/>
  <path d="M0 0 H1 V1 Z" fill="green" style="fill: yellow"/>
  <path class="st0" d="M0 0 H1 V1 Z" fill="green"/>
  <path id="b" class="st0" d="M0 0 H1 V1 Z"/>
  <path d="M0 0 H1 V1 Z" style="fill:currentColor;fill-opacity:50%;stroke:none" opacity=".5"/>
  <path d="M0 0 H1 V1 Z" fill="rgb(10%, 20%, 30%)" fill-rule="evenodd" visibility="hidden"/>
  <rect width="1" height="1" style="fill: inherit !important" fill="red"/>
  <path d="M0 0 H1 V1 Z" fill="none"/>
</g>)S"),
                               "t.svg");
  ASSERT_EQ(d.shapes.size(), 8u);
  auto fill = [&](int k) { return d.shapes[k].style.fill.color; };
  EXPECT_EQ(fill(0), (Color3{0, 0, 1}));          // inherited
  EXPECT_EQ(fill(1), (Color3{1, 1, 0}));          // style beats the attribute
  EXPECT_EQ(fill(2), (Color3{1, 0, 0}));          // a sheet rule beats the attribute
  EXPECT_EQ(fill(3)[1], 1.f);                      // #id beats .class
  EXPECT_EQ(fill(4)[0], 1.f);                      // currentColor = orange
  EXPECT_NEAR(d.shapes[4].style.fill_alpha(), 0.5 * 0.5 * 0.5, 1e-12);
  EXPECT_EQ(d.shapes[4].style.stroke.kind, Paint::Kind::None);
  EXPECT_EQ(d.shapes[0].style.stroke.kind, Paint::Kind::Color);
  EXPECT_DOUBLE_EQ(d.shapes[0].style.stroke_width, 3);
  EXPECT_DOUBLE_EQ(d.shapes[0].style.opacity, 0.5);  // the group's
  EXPECT_EQ(d.shapes[5].style.fill_rule, FillRule::EvenOdd);
  EXPECT_FALSE(d.shapes[5].style.visible);
  EXPECT_NEAR(fill(5)[2], 0.3f, 1e-6);
  EXPECT_EQ(fill(6), (Color3{0, 0, 1}));          // inherit from the group, beating rect{navy}
  EXPECT_EQ(d.shapes[7].style.fill.kind, Paint::Kind::None);
  EXPECT_DOUBLE_EQ(d.shapes[7].style.fill_alpha(), 0);
}

TEST(Document, DisplayNoneHidesTheSubtree) {
  const Document d = parse_svg(svg(R"S(<g style="display:none"><rect width="1" height="1"/><text>x</text></g>
<rect width="2" height="2" display="none"/><rect width="3" height="3"/>)S"),
                               "t.svg");
  ASSERT_EQ(d.shapes.size(), 1u);
  EXPECT_DOUBLE_EQ(bounds(d.shapes[0].path).x1, 3);
}

TEST(Document, ArbitraryAttributesAreKept) {
  const Document d = parse_svg(svg(R"S(<path id="eye" d="M0 0 L1 1" data-surf2d='{"extent": 30, "kind": "slope"}'
      data-surf2d-role="curve" inkscape:label="Eye" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"/>)S"),
                               "t.svg");
  const Shape& s = d.shapes.at(0);
  EXPECT_EQ(s.id, "eye");
  ASSERT_NE(s.attribute("data-surf2d"), nullptr);
  EXPECT_EQ(*s.attribute("data-surf2d"), R"S({"extent": 30, "kind": "slope"})S");
  EXPECT_EQ(*s.attribute("data-surf2d-role"), "curve");
  EXPECT_EQ(*s.attribute("inkscape:label"), "Eye");
  EXPECT_EQ(s.label(), "<path id=\"eye\"> (line 2)");
}

TEST(Document, UseSymbolsAndSwitch) {
  const Document d = parse_svg(svg(R"S(<defs><path id="tri" d="M0 0 L10 0 L0 10 Z" fill="red"/>
<symbol id="sym" viewBox="0 0 10 10"><rect width="10" height="10"/></symbol></defs>
<use href="#tri" x="100" y="50" fill="blue"/>
<use xlink:href="#sym" x="0" y="0" width="20" height="20"/>
<switch><foreignObject requiredExtensions="http://ns.adobe.com/AdobeIllustrator/10.0/"/><g><circle r="3"/></g><rect width="9" height="9"/></switch>)S"),
                               "t.svg");
  ASSERT_EQ(d.shapes.size(), 3u);  // defs content not drawn by itself
  EXPECT_DOUBLE_EQ(bounds(d.shapes[0].path).x0, 100);
  EXPECT_EQ(d.shapes[0].style.fill.color, (Color3{1, 0, 0}));  // its own fill beats the use's
  EXPECT_EQ(d.shapes[0].use_line, 4);
  EXPECT_DOUBLE_EQ(bounds(d.shapes[1].path).x1, 20);  // symbol viewBox scaled to 20 x 20
  EXPECT_EQ(d.shapes[2].kind, ShapeKind::Circle);     // the first child whose conditions hold
  const std::string e = error_of(svg(R"S(<g id="a"><use href="#a"/></g>)S"));
  EXPECT_NE(e.find("a cycle"), std::string::npos) << e;
  const Document m = parse_svg(svg(R"S(<use href="#nothing"/><use href="other.svg#x"/>)S"), "t.svg");
  EXPECT_TRUE(has_warning(m, "refers to no element"));
  EXPECT_TRUE(has_warning(m, "refers to another file"));
}

TEST(Document, UseBombsAreRefused) {
  std::string body = R"S(<defs><rect id="l0" width="1" height="1"/>)S";
  for (int k = 1; k <= 8; ++k)
    body += "<g id=\"l" + std::to_string(k) + "\">" + std::string(10, ' ') +
            [&] {
              std::string s;
              for (int j = 0; j < 10; ++j) s += "<use href=\"#l" + std::to_string(k - 1) + "\"/>";
              return s;
            }() +
            "</g>";
  body += "</defs><use href=\"#l8\"/>";
  ReadOptions o;
  o.max_shapes = 100000;
  try {
    parse_svg(svg(body), "bomb.svg", o);
    FAIL() << "10^8 shapes accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 100000 "), std::string::npos) << e.what();
  }
}

TEST(Document, UnsupportedFeaturesAreWarnedNamingTheElement) {
  const Document d = parse_svg(svg(R"S(<defs><linearGradient id="lg"><stop offset="0" stop-color="#123456"/></linearGradient>
<linearGradient id="lg2" xlink:href="#lg" x1="0" x2="1"/>
<radialGradient id="rg"/><pattern id="pat"/><meshgradient id="mg"/></defs>
<text id="caption">hello</text>
<image href="x.png" width="10" height="10"/>
<rect id="f" width="1" height="1" filter="url(#blur)" clip-path="url(#c)" mask="url(#m)"/>
<path id="g1" d="M0 0 H1 V1 Z" fill="url(#lg2)"/>
<path id="g2" d="M0 0 H1 V1 Z" fill="url(#rg) red"/>
<path id="g3" d="M0 0 H1 V1 Z" fill="url(#pat)"/>
<path id="g4" d="M0 0 H1 V1 Z" fill="url(#mg)"/>
<blink/>
<sodipodi:namedview xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"/>)S"),
                               "t.svg");
  EXPECT_TRUE(has_warning(d, "t.svg:5: <text id=\"caption\">: text is not supported"));
  EXPECT_TRUE(has_warning(d, "t.svg:6: <image>: raster images are not supported"));
  EXPECT_TRUE(has_warning(d, "<rect id=\"f\">: filter 'url(#blur)' is not supported"));
  EXPECT_TRUE(has_warning(d, "<rect id=\"f\">: clip-path"));
  EXPECT_TRUE(has_warning(d, "<rect id=\"f\">: mask"));
  EXPECT_TRUE(has_warning(d, "<path id=\"g1\">: fill url(#lg2) is a <linearGradient>"));
  EXPECT_TRUE(has_warning(d, "first stop colour #123456"));
  EXPECT_TRUE(has_warning(d, "<path id=\"g2\">: fill url(#rg) is a <radialGradient> without stops"));
  EXPECT_TRUE(has_warning(d, "<path id=\"g3\">: fill url(#pat) is a <pattern>"));
  EXPECT_TRUE(has_warning(d, "unknown SVG element <blink>"));
  EXPECT_FALSE(has_warning(d, "namedview"));
  EXPECT_FALSE(has_warning(d, "g4"));
  ASSERT_EQ(d.shapes.size(), 5u);
  EXPECT_NEAR(d.shapes[1].style.fill.color[0], 0x12 / 255.f, 1e-6);  // stops through xlink:href
  EXPECT_EQ(d.shapes[2].style.fill.color, (Color3{1, 0, 0}));         // fallback
  EXPECT_EQ(d.shapes[3].style.fill.kind, Paint::Kind::None);
  EXPECT_EQ(d.shapes[4].style.fill.kind, Paint::Kind::Url);           // mesh gradient kept
  EXPECT_EQ(d.shapes[4].style.fill.server, "meshgradient");
  EXPECT_EQ(d.find_all("meshgradient").size(), 1u);
  EXPECT_EQ(d.find("mg")->tag, "meshgradient");
}

TEST(Document, StrictErrorsNameElementLineAndWhatToDo) {
  struct Case {
    std::string body, expect;
  };
  const Case cases[] = {
      {"<path id=\"p\" d=\"M 0 0 L 5\"/>", "t.svg:2: <path id=\"p\"> d: expected x, y for 'L'"},
      {"<path d=\"M 0 0 X\"/>", "<path> d: unexpected 'X'"},
      {"<g transform=\"rotate(1 2)\"><path d=\"M0 0 L1 1\"/></g>", "<g> transform: rotate() needs 1 or 3 numbers"},
      {"<rect width=\"1\" height=\"1\" fill=\"bogus\"/>", "<rect> fill: 'bogus' is not a paint"},
      {"<rect width=\"1\" height=\"1\" style=\"fill red\"/>", "<rect> style: 'fill red'"},
      {"<rect width=\"1\" height=\"1\" opacity=\"high\"/>", "opacity: 'high' is not a number"},
      {"<rect width=\"x\" height=\"1\"/>", "<rect> width: 'x' is not a length"},
      {"<polygon points=\"1 2 3\"/>", "points: has an odd number of coordinates (3)"},
      {"<polygon points=\"1 2 x\"/>", "<polygon> points: expected a number"},
      {"<rect width=\"1\" height=\"1\" fill-rule=\"odd\"/>", "fill-rule: 'odd' is not nonzero or evenodd"},
      {"<style>.a{fill:red</style>", "<style>: unterminated '{' block"},
      {"<path d=\"M0 0 L1 1\" transform=\"scale(1e300) scale(1e300)\"/>", "is not finite"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(svg(c.body));
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.body << "\n  -> " << e;
  }
  // An overflowing transform is named in words, not as a matrix of inf and
  // nan (fuzz/regressions/svg: a symbol's viewBox of 1e308).
  const std::string overflow = error_of(svg("<path d=\"M0 0 L1 1\" transform=\"scale(1e300) scale(1e300) translate(1 1)\"/>"));
  EXPECT_NE(overflow.find("use smaller scales or viewBox sizes"), std::string::npos) << overflow;
  EXPECT_EQ(overflow.find("inf"), std::string::npos) << overflow;
  EXPECT_EQ(overflow.find("nan"), std::string::npos) << overflow;
  EXPECT_NE(error_of("<svg><rect></svg>").find("t.svg:1: not well-formed XML"), std::string::npos);
  EXPECT_NE(error_of("<html/>").find("the root element is <html>, not <svg>"), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of(std::string("\x1f\x8b\x08\x00", 4)).find("gzip-compressed"), std::string::npos);
  std::string deep = "<svg>";
  for (int k = 0; k < 300; ++k) deep += "<g>";
  for (int k = 0; k < 300; ++k) deep += "</g>";
  EXPECT_NE(error_of(deep + "</svg>").find("nested deeper than 256"), std::string::npos);
}

TEST(Document, NamespacePrefixedSvgAndNoNamespace) {
  const Document p = parse_svg(R"S(<svg:svg xmlns:svg="http://www.w3.org/2000/svg" width="10" height="10"><svg:rect width="1" height="1"/></svg:svg>)S", "t.svg");
  EXPECT_EQ(p.shapes.size(), 1u);
  const Document n = parse_svg(R"S(<svg width="10" height="10"><rect width="1" height="1"/></svg>)S", "t.svg");
  EXPECT_EQ(n.shapes.size(), 1u);
  // Elements of another default namespace are not SVG.
  const Document x = parse_svg(R"S(<svg xmlns="http://www.w3.org/2000/svg" width="9" height="9"><foo xmlns="urn:x"><rect width="1" height="1"/></foo></svg>)S", "t.svg");
  EXPECT_TRUE(x.shapes.empty());
}

TEST(Document, DeclaredValuesForOtherReaders) {
  const Document d = parse_svg(svg(R"S(<style>.s{stop-opacity:0.5}</style><defs><meshgradient id="m" x="1" y="2">
<meshrow><meshpatch><stop class="s" path="c 25,-25 75,25 100,0" style="stop-color:#ff0000"/></meshpatch></meshrow>
</meshgradient></defs>)S"),
                               "t.svg");
  const auto stops = d.find_all("stop");
  ASSERT_EQ(stops.size(), 1u);
  EXPECT_EQ(d.declared(*stops[0], "stop-color").value_or(""), "#ff0000");
  EXPECT_EQ(d.declared(*stops[0], "stop-opacity").value_or(""), "0.5");
  EXPECT_FALSE(d.declared(*stops[0], "fill"));
  EXPECT_EQ(*stops[0]->attribute("path"), "c 25,-25 75,25 100,0");
  const std::string msg = d.error(*stops[0], "bad patch").what();
  EXPECT_EQ(msg, "t.svg:3: <stop>: bad patch");
}

}  // namespace
}  // namespace surf2d::svg
