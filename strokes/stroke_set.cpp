#include "strokes/stroke_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "core/color.h"
#include "photo/io.h"
#include "svg/errors.h"

namespace surf2d::strokes {

const char* role_name(Role r) {
  switch (r) {
    case Role::Edge: return "edge";
    case Role::Barrier: return "barrier";
    case Role::Texture: return "texture";
  }
  return "?";
}

int StrokeSet::count(Role r) const {
  int n = 0;
  for (const Stroke& s : strokes) n += s.role == r;
  return n;
}

namespace {

struct RoleColor {
  Color3 rgb;
  Role role;
  double strength;
  const char* name;
};
constexpr RoleColor kRoleColors[] = {
    {{0, 1, 0}, Role::Edge, 1, "green #00ff00 edge"},
    {{1, 0, 0}, Role::Barrier, 1, "red #ff0000 barrier"},
    {{1, 1, 1}, Role::Texture, 1, "white #ffffff texture (raise)"},
    {{0, 0, 1}, Role::Texture, -1, "blue #0000ff texture (lower)"},
};

std::string hex(const Color3& c) { return to_hex_color(c); }

}  // namespace

bool role_of_color(const Color3& c, Role* role, double* strength) {
  const float m = std::max({c[0], c[1], c[2]});
  if (!(m > 0)) return false;
  double best = 1e9;
  const RoleColor* pick = nullptr;
  for (const RoleColor& rc : kRoleColors) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (c[k] / m - rc.rgb[k]) * (c[k] / m - rc.rgb[k]);
    if (d2 < best) best = d2, pick = &rc;
  }
  if (best > 0.35 * 0.35) return false;
  if (role) *role = pick->role;
  if (strength) *strength = pick->strength;
  return true;
}

std::string role_colors_text() {
  std::string s;
  for (const RoleColor& rc : kRoleColors) s += (s.empty() ? "" : ", ") + std::string(rc.name);
  return s;
}

std::vector<std::uint8_t> role_mask(const StrokeSet& set, Role role) {
  std::vector<std::uint8_t> m(std::size_t(set.width) * set.height, 0);
  for (const Stroke& s : set.strokes)
    if (s.role == role)
      for (std::int32_t p : s.pixels) m[static_cast<std::size_t>(p)] = 1;
  return m;
}

namespace {

struct OverBudget {};

/// Collects the pixels of one stroke in a full-size scratch image (reset
/// after each stroke), counting the work against a budget.
class Painter {
 public:
  Painter(int w, int h, double budget) : w_(w), h_(h), on_(std::size_t(w) * h, 0), budget_(budget) {}

  /// Pixels whose centre lies within r of segment a-b.
  void capsule(Vec2 a, Vec2 b, double r) {
    const int x0 = clamp_x(std::floor(std::min(a.x, b.x) - r - 0.5)), x1 = clamp_x(std::ceil(std::max(a.x, b.x) + r));
    const int y0 = clamp_y(std::floor(std::min(a.y, b.y) - r - 0.5)), y1 = clamp_y(std::ceil(std::max(a.y, b.y) + r));
    if (x1 < x0 || y1 < y0) return;
    charge(double(x1 - x0 + 1) * (y1 - y0 + 1));
    const Vec2 d = b - a;
    const double len2 = dot(d, d);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Vec2 c{x + 0.5, y + 0.5};
        const double t = len2 > 0 ? std::clamp(dot(c - a, d) / len2, 0.0, 1.0) : 0.0;
        const Vec2 q = a + t * d;
        if (dot(c - q, c - q) <= r * r) set(x, y);
      }
  }

  /// Pixels whose centre the closed polygons fill (nonzero or even-odd).
  void fill(const std::vector<std::vector<Vec2>>& polygons, bool evenodd) {
    struct Edge {
      Vec2 a, b;
      int dir;
    };
    std::vector<Edge> edges;
    double ymin = HUGE_VAL, ymax = -HUGE_VAL;
    for (const auto& poly : polygons)
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        if (a.y == b.y) continue;
        edges.push_back(a.y < b.y ? Edge{a, b, 1} : Edge{b, a, -1});
        ymin = std::min(ymin, std::min(a.y, b.y));
        ymax = std::max(ymax, std::max(a.y, b.y));
      }
    if (edges.empty()) return;
    std::sort(edges.begin(), edges.end(), [](const Edge& p, const Edge& q) { return p.a.y < q.a.y; });
    const int y0 = clamp_y(std::floor(ymin - 0.5)), y1 = clamp_y(std::ceil(ymax));
    std::vector<std::pair<double, int>> xs;
    for (int y = y0; y <= y1; ++y) {
      const double yc = y + 0.5;
      xs.clear();
      for (const Edge& e : edges) {
        if (e.a.y > yc) break;
        if (yc >= e.b.y) continue;
        xs.push_back({e.a.x + (yc - e.a.y) / (e.b.y - e.a.y) * (e.b.x - e.a.x), e.dir});
      }
      charge(double(edges.size()) / 8 + 1);
      std::sort(xs.begin(), xs.end());
      int winding = 0;
      for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
        winding += evenodd ? 1 : xs[k].second;
        const bool inside = evenodd ? (winding & 1) : winding != 0;
        if (!inside) continue;
        const int xa = clamp_x(std::ceil(xs[k].first - 0.5)), xb = clamp_x(std::ceil(xs[k + 1].first - 0.5) - 1);
        if (xs[k + 1].first - 0.5 < 0 || xs[k].first - 0.5 > w_ - 1) continue;
        charge(xb - xa + 1);
        for (int x = xa; x <= xb; ++x) set(x, y);
      }
    }
  }

  /// The collected pixels (sorted) and their box; the scratch is cleared.
  void take(Stroke& s) {
    std::sort(touched_.begin(), touched_.end());
    s.pixels = touched_;
    s.x0 = w_, s.y0 = h_, s.x1 = 0, s.y1 = 0;
    for (std::int32_t p : touched_) {
      on_[static_cast<std::size_t>(p)] = 0;
      const int x = p % w_, y = p / w_;
      s.x0 = std::min(s.x0, x), s.x1 = std::max(s.x1, x + 1);
      s.y0 = std::min(s.y0, y), s.y1 = std::max(s.y1, y + 1);
    }
    touched_.clear();
  }

 private:
  int clamp_x(double v) const { return static_cast<int>(std::clamp(v, -1.0, double(w_))); }
  int clamp_y(double v) const { return static_cast<int>(std::clamp(v, -1.0, double(h_))); }
  void set(int x, int y) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
    const std::size_t i = std::size_t(y) * w_ + x;
    if (!on_[i]) on_[i] = 1, touched_.push_back(static_cast<std::int32_t>(i));
  }
  void charge(double work) {
    budget_ -= work;
    if (budget_ < 0) throw OverBudget{};
  }
  int w_, h_;
  std::vector<std::uint8_t> on_;
  std::vector<std::int32_t> touched_;
  double budget_;
};

/// The attribute on the shape, else on its nearest enclosing group.
const std::string* inherited(const svg::Document& doc, const svg::Shape& s, std::string_view name) {
  if (const std::string* v = s.attribute(name)) return v;
  for (int g = s.group; g >= 0 && g < static_cast<int>(doc.groups.size()); g = doc.groups[g].parent)
    if (const std::string* v = find_attribute(doc.groups[g].attributes, name)) return v;
  return nullptr;
}

/// A cubic flattened into about one point per pixel of control polygon.
void flatten(const svg::Cubic& c, std::vector<Vec2>& out) {
  const double len = norm(c.p1 - c.p0) + norm(c.p2 - c.p1) + norm(c.p3 - c.p2);
  const bool straight = c.source == svg::SegmentSource::Line || c.source == svg::SegmentSource::Close;
  const int n = straight ? 1 : static_cast<int>(std::clamp(std::ceil(len), 1.0, 4096.0));
  for (int k = 1; k <= n; ++k) out.push_back(svg::evaluate(c, double(k) / n));
}

}  // namespace

StrokeSet svg_strokes(const svg::Document& doc, int width, int height, const StrokeReadOptions& options) {
  if (width < 1 || height < 1) throw ArgumentError("strokes: the photo must be at least 1 x 1");
  StrokeSet set;
  set.width = width;
  set.height = height;
  set.source = doc.source;
  const std::string& src = doc.source;
  for (const auto& w : doc.warnings) set.warnings.push_back(w);
  const Box2 page = doc.page;
  const double sx = page.empty() || page.x1 <= page.x0 ? 1 : width / (page.x1 - page.x0);
  const double sy = page.empty() || page.y1 <= page.y0 ? 1 : height / (page.y1 - page.y0);
  const Vec2 origin = page.empty() ? Vec2{0, 0} : Vec2{page.x0, page.y0};
  if (!std::isfinite(sx) || !std::isfinite(sy) || !std::isfinite(origin.x) || !std::isfinite(origin.y) || !(sx > 0) ||
      !(sy > 0))
    throw InputError(src + ": its page (viewBox or width x height) cannot be mapped onto the " + std::to_string(width) +
                     " x " + std::to_string(height) + " photo; give it the photo's size");
  if (std::fabs(sx / sy - 1) > 0.01)
    set.warnings.push_back(src + ": its page's aspect ratio differs from the photo's (" + std::to_string(width) + " x " +
                           std::to_string(height) + "): x and y are scaled differently");
  auto map = [&](Vec2 p) { return Vec2{(p.x - origin.x) * sx, (p.y - origin.y) * sy}; };
  Painter paint(width, height, options.max_coverage * double(width) * height + 1e6);
  int empty = 0;
  try {
    for (const svg::Shape& s : doc.shapes) {
      const std::string where = src + ":" + std::to_string(s.line) + ": " + s.label();
      if (!s.style.visible) {
        set.warnings.push_back(where + ": hidden (visibility); not used as a stroke");
        continue;
      }
      Stroke st;
      st.label = s.label();
      // geometry first: a shape the reader gave no segments is skipped
      const bool stroked = s.style.stroke.kind != svg::Paint::Kind::None && s.document_stroke_width() > 0;
      const bool filled = !stroked && s.style.fill.kind != svg::Paint::Kind::None;
      if (!stroked && !filled)
        throw InputError(where + ": has neither a stroke (with a width > 0) nor a fill; give it a stroke and a "
                                 "stroke-width, or remove it");
      const svg::Paint& paint_used = stroked ? s.style.stroke : s.style.fill;
      const std::optional<Color3> color =
          paint_used.kind == svg::Paint::Kind::Color ? std::optional<Color3>(paint_used.color) : std::nullopt;
      if (const std::string* r = inherited(doc, s, "data-surf2d-role")) {
        if (*r == "edge") st.role = Role::Edge;
        else if (*r == "barrier") st.role = Role::Barrier;
        else if (*r == "texture") st.role = Role::Texture;
        else
          throw InputError(printable(where + ": data-surf2d-role " + quoted_text(*r) + " is not edge, barrier or texture"));
        if (color && st.role == Role::Edge) st.color = *color;
      } else {
        if (!color)
          throw InputError(where + ": its " + (stroked ? "stroke" : "fill") +
                           " is not a plain colour, so it has no role; paint it " + role_colors_text() +
                           ", or set data-surf2d-role=\"edge|barrier|texture\"");
        if (!role_of_color(*color, &st.role, &st.strength))
          throw InputError(where + ": its " + (stroked ? "stroke" : "fill") + " colour " + hex(*color) +
                           " is no stroke colour; paint it " + role_colors_text() +
                           ", or set data-surf2d-role=\"edge|barrier|texture\"");
      }
      if (const std::string* v = inherited(doc, s, "data-surf2d-strength")) {
        char* end = nullptr;
        const double k = std::strtod(v->c_str(), &end);
        if (v->empty() || end != v->c_str() + v->size() || !std::isfinite(k) || k < -1 || k > 1)
          throw InputError(where + ": data-surf2d-strength " + quoted_text(*v) + " must be a number from -1 to 1");
        if (st.role != Role::Texture)
          set.warnings.push_back(where + ": data-surf2d-strength is for texture strokes; ignored on a " +
                                 role_name(st.role) + " stroke");
        st.strength *= k;
      }
      std::vector<std::vector<Vec2>> lines;
      for (const svg::Subpath& sub : s.path.subpaths) {
        std::vector<Vec2> line{map(sub.segments.empty() ? sub.start : sub.segments.front().p0)};
        for (const svg::Cubic& c0 : sub.segments) {
          const svg::Cubic c{map(c0.p0), map(c0.p1), map(c0.p2), map(c0.p3), c0.source, c0.command};
          for (Vec2 q : {c.p0, c.p1, c.p2, c.p3})
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || std::fabs(q.x) > 1e7 || std::fabs(q.y) > 1e7)
              throw InputError(where + ": coordinates too large to map onto the photo; is its page the photo's?");
          flatten(c, line);
        }
        if (sub.closed && stroked) line.push_back(line.front());
        lines.push_back(std::move(line));
      }
      if (stroked) {
        const double r = std::max(0.75, 0.5 * s.document_stroke_width() * std::sqrt(sx * sy));
        if (!std::isfinite(r) || r > 0.5 * std::hypot(width, height))
          throw InputError(where + ": its stroke is wider than the photo (stroke-width " +
                           std::to_string(s.style.stroke_width) + " in its own units); is its page the photo's?");
        for (const auto& line : lines)
          for (std::size_t i = 0; i < line.size(); ++i) paint.capsule(line[i], line[std::min(i + 1, line.size() - 1)], r);
      } else {
        paint.fill(lines, s.style.fill_rule == svg::FillRule::EvenOdd);
      }
      paint.take(st);
      if (st.pixels.empty()) {
        ++empty;
        set.warnings.push_back(where + ": covers no pixel of the photo; ignored");
        continue;
      }
      set.strokes.push_back(std::move(st));
    }
  } catch (const OverBudget&) {
    throw InputError(src + ": its strokes cover the " + std::to_string(width) + " x " + std::to_string(height) +
                     " photo more than " + std::to_string(static_cast<int>(options.max_coverage)) +
                     " times over; is its page (viewBox, width, height) the photo's, and are the stroke widths in "
                     "its units?");
  }
  if (set.strokes.empty())
    throw InputError(src + (empty ? ": none of its strokes covers a pixel of the photo; is its page the photo's?"
                                  : ": no strokes (paths or shapes with a stroke or fill); paint " +
                                        role_colors_text()));
  return set;
}

StrokeSet picture_strokes(const photo::Photo& pic, int width, int height, const std::string& source) {
  if (pic.width != width || pic.height != height)
    throw InputError(source + ": the stroke picture is " + std::to_string(pic.width) + " x " +
                     std::to_string(pic.height) + ", the photo " + std::to_string(width) + " x " +
                     std::to_string(height) + " (after EXIF orientation); paint the strokes on a picture of the "
                     "photo's size");
  StrokeSet set;
  set.width = width;
  set.height = height;
  set.source = source;
  const std::size_t n = pic.pixel_count();
  // class per pixel: 0 background, 1 + index into kRoleColours
  std::vector<std::uint8_t> cls(n, 0);
  long long unknown = 0;
  std::string first_unknown;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float* p = pic.pixel(x, y);
      if (pic.has_alpha() && p[pic.channels - 1] < 0.5f) continue;
      const Color3 c = pic.color_channels() == 3 ? Color3{p[0], p[1], p[2]} : Color3{p[0], p[0], p[0]};
      if (std::max({c[0], c[1], c[2]}) < 0.25f) continue;
      Role role;
      double strength;
      if (!role_of_color(c, &role, &strength)) {
        if (unknown++ == 0) first_unknown = "(" + std::to_string(x) + ", " + std::to_string(y) + ") is " + hex(c);
        continue;
      }
      for (std::size_t k = 0; k < std::size(kRoleColors); ++k)
        if (kRoleColors[k].role == role && kRoleColors[k].strength == strength)
          cls[std::size_t(y) * width + x] = static_cast<std::uint8_t>(k + 1);
    }
  if (unknown)
    throw InputError(source + ": pixel " + first_unknown + " (and " + std::to_string(unknown - 1) +
                     " more) is no stroke colour; paint " + role_colors_text() + " on black or transparent");
  // 8-connected patches of one class, in the order of their first pixel
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::int32_t> stack;
  for (std::size_t start = 0; start < n; ++start) {
    if (!cls[start] || seen[start]) continue;
    const RoleColor& rc = kRoleColors[cls[start] - 1];
    Stroke st;
    st.role = rc.role;
    st.strength = rc.strength;
    const int sx0 = static_cast<int>(start % width), sy0 = static_cast<int>(start / width);
    st.label = std::string("the ") + rc.name + " patch at (" + std::to_string(sx0) + ", " + std::to_string(sy0) + ")";
    stack.assign(1, static_cast<std::int32_t>(start));
    seen[start] = 1;
    while (!stack.empty()) {
      const std::int32_t p = stack.back();
      stack.pop_back();
      st.pixels.push_back(p);
      const int x = p % width, y = p / width;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= width || qy >= height) continue;
          const std::size_t q = std::size_t(qy) * width + qx;
          if (cls[q] == cls[start] && !seen[q]) seen[q] = 1, stack.push_back(static_cast<std::int32_t>(q));
        }
    }
    std::sort(st.pixels.begin(), st.pixels.end());
    st.x0 = width, st.y0 = height;
    for (std::int32_t p : st.pixels) {
      const int x = p % width, y = p / width;
      st.x0 = std::min(st.x0, x), st.x1 = std::max(st.x1, x + 1);
      st.y0 = std::min(st.y0, y), st.y1 = std::max(st.y1, y + 1);
    }
    set.strokes.push_back(std::move(st));
  }
  if (set.strokes.empty())
    throw InputError(source + ": no strokes (every pixel is black, dark or transparent); paint " +
                     role_colors_text() + " on black or transparent");
  return set;
}

StrokeSet read_strokes(const std::filesystem::path& path, int width, int height, double max_pixels) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  StrokeSet set;
  if (ext == ".svg") {
    set = svg_strokes(svg::read_svg(path), width, height);
  } else {
    photo::ReadOptions ro;
    if (max_pixels > 0) ro.max_pixels = max_pixels;
    photo::Photo pic = photo::read_photo(path, ro, &set.warnings);
    photo::apply_orientation(pic);
    Warnings w = std::move(set.warnings);
    set = picture_strokes(pic, width, height, path.string());
    set.warnings.insert(set.warnings.begin(), w.begin(), w.end());
  }
  if (set.count(Role::Edge) == 0)
    throw InputError(path.string() + ": no edge strokes (green #00ff00, or data-surf2d-role=\"edge\"); barrier and "
                                     "texture strokes only act on the surfaces of edge strokes");
  return set;
}

}  // namespace surf2d::strokes
