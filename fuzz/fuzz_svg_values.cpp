// The value parsers of svg/ that other readers reuse (mesh gradients): path
// data, transforms, colours and paints, lengths, CSS declarations, number
// lists. The first byte picks the parser, the rest is the value. Only
// svg::SyntaxError (an InputError) may come out; path data that parses must
// write (to_path_data) and read back to the same geometry.
#include "fuzz/harness.h"
#include "svg/color.h"
#include "svg/css.h"
#include "svg/errors.h"
#include "svg/length.h"
#include "svg/path.h"
#include "svg/transform.h"

namespace {

using namespace surf2d;

bool same_geometry(const svg::Path& a, const svg::Path& b) {
  // Closing lines may be written as explicit segments: compare the points.
  std::vector<Vec2> pa, pb;
  for (const auto* p : {&a, &b}) {
    std::vector<Vec2>& out = p == &a ? pa : pb;
    for (const svg::Subpath& s : p->subpaths) {
      out.push_back(s.start);
      for (const svg::Cubic& c : s.segments) out.insert(out.end(), {c.p1, c.p2, c.p3});
    }
  }
  return pa == pb;
}

}  // namespace

SURF2D_FUZZ_TARGET(std::string_view data) {
  if (data.empty()) return;
  const unsigned kind = static_cast<unsigned char>(data[0]) % 7;
  const std::string_view value = data.substr(1);
  fuzz::expect_input_errors(
      [&] {
        switch (kind) {
          case 0: {
            const svg::Path p = svg::parse_path_data(value);
            const svg::Path back = svg::parse_path_data(svg::to_path_data(p));
            fuzz::expect(same_geometry(p, back), "path data changed when written and read back");
            break;
          }
          case 1: {
            svg::PathOptions o;
            o.implicit_start = true;
            o.start = {10, 20};
            svg::parse_path_data(value, o);
            break;
          }
          case 2: svg::parse_transform(value); break;
          case 3: svg::parse_color(value); svg::parse_paint(value); break;
          case 4: svg::parse_length(value); break;
          case 5: svg::parse_declarations(value); break;
          default: svg::parse_number_list(value); break;
        }
      },
      /*name=*/"");
}
