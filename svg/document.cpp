// The document reader: the tree walk (groups, viewports, <use>, <switch>),
// the basic shapes' geometry, the page, and the Document helpers.
#include "svg/document.h"

#include <cmath>
#include <fstream>
#include <iterator>

#include "svg/detail/reader.h"
#include "svg/detail/scan.h"
#include "svg/detail/xml.h"
#include "svg/errors.h"
#include "svg/length.h"

namespace surf2d::svg {

std::string to_string(ShapeKind k) {
  switch (k) {
    case ShapeKind::Path: return "path";
    case ShapeKind::Rect: return "rect";
    case ShapeKind::Circle: return "circle";
    case ShapeKind::Ellipse: return "ellipse";
    case ShapeKind::Line: return "line";
    case ShapeKind::Polyline: return "polyline";
    case ShapeKind::Polygon: return "polygon";
  }
  return "path";
}

std::string Shape::label() const {
  std::string s = "<";
  s.append(to_string(kind));
  if (!id.empty()) s.append(" id=\"").append(printable(id)).append("\"");  // (an id may hold control characters)
  s.append("> (line ").append(std::to_string(line));
  if (use_line > 0) s.append(", drawn by the <use> at line ").append(std::to_string(use_line));
  s.append(")");
  return s;
}

const Element* Document::find(std::string_view id) const {
  std::vector<const Element*> stack{&root};
  while (!stack.empty()) {
    const Element* e = stack.back();
    stack.pop_back();
    if (const std::string* v = e->attribute("id"); v && *v == id) return e;
    for (auto it = e->children.rbegin(); it != e->children.rend(); ++it) stack.push_back(&*it);
  }
  return nullptr;
}

const Element* Document::href_target(const Element& e) const {
  const std::string* href = e.attribute("href");
  if (!href) href = e.attribute("xlink:href");
  if (!href || href->size() < 2 || (*href)[0] != '#') return nullptr;
  return find(std::string_view(*href).substr(1));
}

ParseError Document::error(const Element& e, const std::string& message) const {
  return ParseError(source, e.line, e.label() + ": " + message);
}

std::optional<std::string> Document::declared(const Element& e, std::string_view property) const {
  const auto decl = detail::cascade(*this, e);
  const auto it = decl.find(std::string(property));
  if (it == decl.end()) return std::nullopt;
  return it->second;
}

namespace detail {
namespace {

struct Walk {
  Transform ctm;
  Inherited inherited;
  double opacity = 1;
  int group = -1;
  int depth = 0;
  int use_line = 0;
};

struct ViewBox {
  double x = 0, y = 0, w = 0, h = 0;
};

class Walker {
 public:
  explicit Walker(Reader& r) : r_(r) {}

  double length(const Element& e, const char* attr, double percent_of, double def) const {
    const std::string* v = e.attribute(attr);
    if (!v || trim(*v).empty() || lower(trim(*v)) == "auto") return def;
    const auto l = parse_length(*v);
    if (!l)
      r_.fail(e, attr,
              quoted_text(*v) + " is not a length (a number, optionally with px, mm, cm, in, pt, pc, em, ex or %)");
    return l->to_user(percent_of);
  }
  double nonnegative(const Element& e, const char* attr, double percent_of, double def) const {
    const double v = length(e, attr, percent_of, def);
    if (v < 0 && e.attribute(attr) && v != def) r_.fail(e, attr, "must be >= 0, got " + *e.attribute(attr));
    return v;
  }

  std::optional<ViewBox> view_box(const Element& e) const {
    const std::string* v = e.attribute("viewBox");
    if (!v || trim(*v).empty()) return std::nullopt;
    std::vector<double> n;
    try {
      n = parse_number_list(*v);
    } catch (const SyntaxError& err) {
      r_.fail(e, "viewBox", err.what());
    }
    if (n.size() != 4) r_.fail(e, "viewBox", "needs 4 numbers (min-x min-y width height), got " + std::to_string(n.size()));
    if (!(n[2] > 0 && n[3] > 0))
      r_.fail(e, "viewBox", "width and height must be > 0, got " + quoted_text(*v) + " (a viewBox without area shows nothing)");
    return ViewBox{n[0], n[1], n[2], n[3]};
  }

  /// The viewBox -> viewport transform (SVG 2 §8.2) for the viewport
  /// (x, y, w, h) and the element's preserveAspectRatio.
  Transform fit(const Element& e, const ViewBox& vb, double x, double y, double w, double h) const {
    std::string par = "xMidYMid meet";
    if (const std::string* v = e.attribute("preserveAspectRatio"); v && !trim(*v).empty()) par = *v;
    std::vector<std::string> words;
    for (std::size_t i = 0; i < par.size();) {
      while (i < par.size() && is_space(par[i])) ++i;
      const std::size_t from = i;
      while (i < par.size() && !is_space(par[i])) ++i;
      if (i > from) words.push_back(par.substr(from, i - from));
    }
    if (!words.empty() && words[0] == "defer") words.erase(words.begin());
    bool slice = false;
    if (words.size() == 2) {
      if (words[1] == "slice") slice = true;
      else if (words[1] != "meet") words.clear();
    }
    static const char* kAlign[] = {"none",     "xMinYMin", "xMidYMin", "xMaxYMin", "xMinYMid",
                                   "xMidYMid", "xMaxYMid", "xMinYMax", "xMidYMax", "xMaxYMax"};
    int align = -1;
    if (!words.empty() && words.size() <= 2)
      for (int k = 0; k < 10; ++k)
        if (words[0] == kAlign[k]) align = k;
    if (align < 0)
      r_.fail(e, "preserveAspectRatio",
              quoted_text(par) + " is not [defer] none|xMinYMin|...|xMaxYMax [meet|slice]");
    double sx = w / vb.w, sy = h / vb.h;
    double tx = x - vb.x * sx, ty = y - vb.y * sy;
    if (align > 0) {
      const double s = slice ? std::fmax(sx, sy) : std::fmin(sx, sy);
      const int ax = (align - 1) % 3, ay = (align - 1) / 3;  // 0 min, 1 mid, 2 max
      tx = x - vb.x * s + (w - vb.w * s) * ax / 2;
      ty = y - vb.y * s + (h - vb.h * s) * ay / 2;
      sx = sy = s;
    }
    return {sx, 0, 0, sy, tx, ty};
  }

  Transform own_transform(const Element& e) const {
    const std::string* v = e.attribute("transform");
    if (!v) return {};
    try {
      return parse_transform(*v);
    } catch (const SyntaxError& err) {
      r_.fail(e, "transform", err.what());
    }
  }

  void walk_children(const Element& e, const Walk& w) {
    for (const Element& c : e.children) element(c, w);
  }

  void element(const Element& e, const Walk& parent);

 private:
  int push_group(const Element& e, const Walk& w, double own_opacity) {
    if (r_.doc.groups.size() >= r_.options.max_shapes)
      r_.fail(e, "", "more than " + std::to_string(r_.options.max_shapes) + " groups (after expanding <use>); refused");
    Group g;
    g.tag = e.tag;
    g.id = e.id();
    if (const std::string* l = e.attribute("inkscape:label")) g.label = *l;
    if (const std::string* m = e.attribute("inkscape:groupmode")) g.layer = *m == "layer";
    g.line = e.line;
    g.parent = w.group;
    g.attributes = e.attributes;
    g.transform = w.ctm;
    g.opacity = own_opacity;
    {
      const auto decl = r_.cascade(e);
      if (const auto it = decl.find("mix-blend-mode"); it != decl.end()) g.mix_blend_mode = lower(trim(it->second));
    }
    r_.doc.groups.push_back(std::move(g));
    return static_cast<int>(r_.doc.groups.size()) - 1;
  }

  void viewport(const Element& e, const Element& box_source, Walk w, double x, double y, double width, double height,
                const Element& content) {
    // Percentages inside refer to this viewport.
    const double saved[3] = {r_.viewport_width, r_.viewport_height, r_.viewport_diagonal};
    if (const auto vb = view_box(box_source)) {
      w.ctm = w.ctm * fit(box_source, *vb, x, y, width, height);
      r_.viewport_width = vb->w;
      r_.viewport_height = vb->h;
    } else {
      w.ctm = w.ctm * Transform::translate(x, y);
      r_.viewport_width = width;
      r_.viewport_height = height;
    }
    r_.viewport_diagonal = std::sqrt((r_.viewport_width * r_.viewport_width + r_.viewport_height * r_.viewport_height) / 2);
    r_.warn(e, "a nested viewport does not clip here (content outside it is drawn)", w.use_line);
    walk_children(content, w);
    r_.viewport_width = saved[0];
    r_.viewport_height = saved[1];
    r_.viewport_diagonal = saved[2];
  }

  void use(const Element& e, Walk w);
  void shape(const Element& e, const Walk& w, const Computed& c);

  Reader& r_;
  std::vector<const Element*> use_stack_;
};

bool is_silent(const std::string& t) {
  static const char* kSilent[] = {"defs",    "title",        "desc",      "metadata", "style",  "linearGradient",
                                  "radialGradient", "meshgradient", "pattern", "clipPath", "mask", "marker",
                                  "filter",  "symbol",       "font",      "font-face", "view",  "cursor",
                                  "hatch",   "solidcolor",   "stop"};
  for (const char* s : kSilent)
    if (t == s) return true;
  return false;
}

const char* unsupported_reason(const std::string& t) {
  if (t == "text") return "text is not supported; ignored (convert it to paths, e.g. Inkscape: Path > Object to Path)";
  if (t == "image") return "raster images are not supported; ignored";
  if (t == "foreignObject") return "foreign content is not supported; ignored";
  if (t == "video" || t == "audio" || t == "iframe" || t == "canvas") return "media elements are not supported; ignored";
  if (t == "script") return "scripts are not run; ignored";
  if (t == "animate" || t == "animateMotion" || t == "animateTransform" || t == "set" || t == "discard" ||
      t == "animateColor")
    return "animation is not supported; the static document is read";
  return nullptr;
}

bool conditions_hold(const Element& e) {
  // SVG 2 §5.8: requiredExtensions lists extensions we do not implement.
  // An empty list is false too; systemLanguage is taken as matching.
  return e.attribute("requiredExtensions") == nullptr;
}

void Walker::element(const Element& e, const Walk& parent) {
  if (!e.svg || is_silent(e.tag)) return;
  if (parent.depth > r_.options.max_depth)
    r_.fail(e, "", "nested deeper than " + std::to_string(r_.options.max_depth) + " levels (through <use>); refused");
  static const char* kKnown[] = {"g",    "a",      "svg",     "switch",   "use",     "path",
                                 "rect", "circle", "ellipse", "line",     "polyline", "polygon"};
  bool known = false;
  for (const char* k : kKnown) known = known || e.tag == k;
  if (!known) {
    const char* reason = unsupported_reason(e.tag);
    r_.warn(e, reason ? reason : "unknown SVG element <" + e.tag + ">; ignored", parent.use_line);
    return;
  }
  Walk w = parent;
  w.depth = parent.depth + 1;
  const Computed c = r_.compute(e, parent.inherited, parent.use_line);
  if (!c.display) return;
  w.ctm = parent.ctm * own_transform(e);
  w.inherited = c.inherited;
  w.opacity = parent.opacity * c.opacity;
  if (e.tag == "g" || e.tag == "a") {
    w.group = push_group(e, w, c.opacity);
    walk_children(e, w);
  } else if (e.tag == "switch") {
    w.group = push_group(e, w, c.opacity);
    for (const Element& child : e.children)
      if (child.svg && conditions_hold(child) && !is_silent(child.tag)) {
        element(child, w);
        break;
      }
  } else if (e.tag == "svg") {
    w.group = push_group(e, w, c.opacity);
    const double x = length(e, "x", r_.viewport_width, 0), y = length(e, "y", r_.viewport_height, 0);
    const double width = nonnegative(e, "width", r_.viewport_width, r_.viewport_width);
    const double height = nonnegative(e, "height", r_.viewport_height, r_.viewport_height);
    if (width > 0 && height > 0) viewport(e, e, w, x, y, width, height, e);
  } else if (e.tag == "use") {
    use(e, w);
  } else {
    shape(e, w, c);
  }
}

void Walker::use(const Element& e, Walk w) {
  const std::string* href = e.attribute("href");
  if (!href) href = e.attribute("xlink:href");
  if (!href || trim(*href).empty()) {
    r_.warn(e, "has no href; ignored", w.use_line);
    return;
  }
  const std::string ref(trim(*href));
  if (ref[0] != '#') {
    r_.warn(e, "href " + quoted_text(ref) + " refers to another file; not supported, ignored", w.use_line);
    return;
  }
  const auto it = r_.ids.find(std::string_view(ref).substr(1));
  if (it == r_.ids.end()) {
    r_.warn(e, "href " + quoted_text(ref) + " refers to no element; ignored", w.use_line);
    return;
  }
  const Element& target = *it->second;
  for (const Element* active : use_stack_)
    if (active == &target)
      r_.fail(e, "href", quoted_text(ref) + " refers to an element that contains this <use> (a cycle); refused");
  if (use_stack_.size() >= static_cast<std::size_t>(r_.options.max_depth))
    r_.fail(e, "href", "<use> chain deeper than " + std::to_string(r_.options.max_depth) + "; refused");
  const double x = length(e, "x", r_.viewport_width, 0), y = length(e, "y", r_.viewport_height, 0);
  w.ctm = w.ctm * Transform::translate(x, y);
  w.group = push_group(e, w, 1);
  if (w.use_line == 0) w.use_line = e.line;
  use_stack_.push_back(&target);
  if (target.tag == "symbol" || target.tag == "svg") {
    const Computed c = r_.compute(target, w.inherited, w.use_line);
    if (c.display) {
      Walk inner = w;
      inner.inherited = c.inherited;
      inner.opacity = w.opacity * c.opacity;
      inner.ctm = w.ctm * own_transform(target);
      const double width = nonnegative(e, "width", r_.viewport_width,
                                       nonnegative(target, "width", r_.viewport_width, r_.viewport_width));
      const double height = nonnegative(e, "height", r_.viewport_height,
                                        nonnegative(target, "height", r_.viewport_height, r_.viewport_height));
      if (width > 0 && height > 0) viewport(target, target, inner, 0, 0, width, height, target);
    }
  } else {
    element(target, w);
  }
  use_stack_.pop_back();
}

void Walker::shape(const Element& e, const Walk& w, const Computed& c) {
  const double vw = r_.viewport_width, vh = r_.viewport_height, vd = r_.viewport_diagonal;
  Shape s;
  s.id = e.id();
  s.line = e.line;
  Path local;  // stays empty for zero sizes: the spec disables rendering
  const std::string& t = e.tag;
  if (t == "path") {
    s.kind = ShapeKind::Path;
    const std::string* d = e.attribute("d");
    if (!d) return;
    try {
      local = parse_path_data(*d, r_.options.path);
    } catch (const SyntaxError& err) {
      r_.fail(e, "d", err.what());
    }
    if (local.empty() && !trim(*d).empty())
      r_.warn(e, "path data draws nothing (only moveto); ignored", w.use_line);
  } else if (t == "rect") {
    s.kind = ShapeKind::Rect;
    const double x = length(e, "x", vw, 0), y = length(e, "y", vh, 0);
    const double width = nonnegative(e, "width", vw, 0), height = nonnegative(e, "height", vh, 0);
    double rx = nonnegative(e, "rx", vw, -1), ry = nonnegative(e, "ry", vh, -1);
    if (rx < 0 && ry < 0) rx = ry = 0;
    else if (rx < 0) rx = ry;
    else if (ry < 0) ry = rx;
    rx = std::fmin(rx, width / 2);
    ry = std::fmin(ry, height / 2);
    if (width > 0 && height > 0) local = rect_path(x, y, width, height, rx, ry);
  } else if (t == "circle") {
    s.kind = ShapeKind::Circle;
    const double r = nonnegative(e, "r", vd, 0);
    if (r > 0) local = ellipse_path(length(e, "cx", vw, 0), length(e, "cy", vh, 0), r, r);
  } else if (t == "ellipse") {
    s.kind = ShapeKind::Ellipse;
    double rx = nonnegative(e, "rx", vw, -1), ry = nonnegative(e, "ry", vh, -1);
    if (rx < 0) rx = ry;
    if (ry < 0) ry = rx;
    if (rx > 0 && ry > 0) local = ellipse_path(length(e, "cx", vw, 0), length(e, "cy", vh, 0), rx, ry);
  } else if (t == "line") {
    s.kind = ShapeKind::Line;
    const Vec2 a{length(e, "x1", vw, 0), length(e, "y1", vh, 0)}, b{length(e, "x2", vw, 0), length(e, "y2", vh, 0)};
    local = polyline_path({a, b}, false);
  } else {  // polyline, polygon
    s.kind = t == "polygon" ? ShapeKind::Polygon : ShapeKind::Polyline;
    std::vector<double> n;
    if (const std::string* p = e.attribute("points")) {
      try {
        n = parse_number_list(*p);
      } catch (const SyntaxError& err) {
        r_.fail(e, "points", err.what());
      }
    }
    if (n.size() % 2 != 0)
      r_.fail(e, "points", "has an odd number of coordinates (" + std::to_string(n.size()) + "); give x,y pairs");
    std::vector<Vec2> pts;
    for (std::size_t k = 0; k + 1 < n.size(); k += 2) pts.push_back({n[k], n[k + 1]});
    if (pts.size() >= 2) local = polyline_path(pts, s.kind == ShapeKind::Polygon);
  }
  // Drop subpaths that draw nothing.
  std::erase_if(local.subpaths, [](const Subpath& sp) { return sp.segments.empty(); });
  if (local.subpaths.empty()) return;
  if (!std::isfinite(w.ctm.a) || !std::isfinite(w.ctm.b) || !std::isfinite(w.ctm.c) || !std::isfinite(w.ctm.d) ||
      !std::isfinite(w.ctm.e) || !std::isfinite(w.ctm.f))
    r_.fail(e, "transform",
            "the accumulated transform is not finite (the element's, its ancestors' and the viewBoxes' scales "
            "multiply past the range of numbers); use smaller scales or viewBox sizes");
  if (w.ctm.determinant() == 0) return;  // collapsed to a line or point: draws nothing
  s.path = transformed(local, w.ctm);
  const Box2 box = bounds(s.path);
  if (!std::isfinite(box.x0) || !std::isfinite(box.x1) || !std::isfinite(box.y0) || !std::isfinite(box.y1))
    r_.fail(e, "", "coordinates overflow after the transforms; scale the drawing down");
  s.transform = w.ctm;
  s.attributes = e.attributes;
  s.group = w.group;
  s.use_line = w.use_line;
  const Inherited& in = c.inherited;
  s.style.fill = in.fill;
  s.style.stroke = in.stroke;
  r_.resolve_paint(s.style.fill, e, "fill", in.color, w.use_line);
  r_.resolve_paint(s.style.stroke, e, "stroke", in.color, w.use_line);
  s.style.fill_opacity = in.fill_opacity;
  s.style.stroke_opacity = in.stroke_opacity;
  s.style.stroke_width = in.stroke_width;
  s.style.fill_rule = in.fill_rule;
  s.style.visible = in.visible;
  s.style.color = in.color;
  s.style.opacity = w.opacity;
  if (r_.doc.shapes.size() >= r_.options.max_shapes)
    r_.fail(e, "", "more than " + std::to_string(r_.options.max_shapes) + " shapes (after expanding <use>); refused");
  r_.doc.shapes.push_back(std::move(s));
}

}  // namespace

void read_document(Document& doc, const ReadOptions& options) {
  Reader r{doc, options, {}};
  const Element& root = doc.root;
  if (root.tag != "svg" || !root.svg)
    throw ParseError(doc.source, root.line, "the root element is <" + root.tag + ">, not <svg>; this is not an SVG document");
  // Ids (the first of repeated ids wins) and style sheets.
  std::vector<const Element*> stack{&root};
  std::vector<const Element*> sheets;
  while (!stack.empty()) {
    const Element* e = stack.back();
    stack.pop_back();
    if (const std::string* id = e->attribute("id"); id && !id->empty()) {
      const auto [it, inserted] = r.ids.emplace(*id, e);
      if (!inserted)
        r.warn(*e, "repeats the id " + quoted_text(*id) + " of the <" + it->second->tag + "> at line " +
                       std::to_string(it->second->line) + "; references use that one");
    }
    if (e->svg && e->tag == "style") sheets.push_back(e);
    for (auto it = e->children.rbegin(); it != e->children.rend(); ++it) stack.push_back(&*it);
  }
  for (const Element* s : sheets) {
    const std::string* type = s->attribute("type");
    if (type && !trim(*type).empty() && lower(trim(*type)) != "text/css") {
      r.warn(*s, "style sheet type " + quoted_text(*type) + " is not supported (only text/css); ignored");
      continue;
    }
    try {
      doc.style_sheet.add(s->text, doc.source + ":" + std::to_string(s->line) + ": <style>", doc.warnings);
    } catch (const SyntaxError& err) {
      r.fail(*s, "", err.what());
    }
  }
  // The page.
  Walker walker(r);
  const auto vb = walker.view_box(root);
  auto size = [&](const char* attr, double vb_size) -> std::optional<double> {
    const std::string* v = root.attribute(attr);
    if (!v || trim(*v).empty() || lower(trim(*v)) == "auto") return std::nullopt;
    const auto l = parse_length(*v);
    if (!l) r.fail(root, attr, quoted_text(*v) + " is not a length (a number, optionally with px, mm, cm, in, pt, pc or %)");
    if (l->is_percent()) {
      if (vb_size <= 0) return std::nullopt;
      return l->to_user(vb_size);
    }
    const double px = l->to_user();
    if (!(px > 0)) r.fail(root, attr, "must be > 0, got " + quoted_text(*v));
    return px;
  };
  std::optional<double> width = size("width", vb ? vb->w : 0), height = size("height", vb ? vb->h : 0);
  bool page_from_content = false;
  if (vb) {
    if (width && !height) height = *width * vb->h / vb->w;
    if (height && !width) width = *height * vb->w / vb->h;
    if (!width) width = vb->w, height = vb->h;
    doc.page = Box2{vb->x, vb->y, vb->x + vb->w, vb->y + vb->h};
    doc.user_to_viewport = walker.fit(root, *vb, 0, 0, *width, *height);
    r.viewport_width = vb->w;
    r.viewport_height = vb->h;
  } else if (width && height) {
    doc.page = Box2{0, 0, *width, *height};
    r.viewport_width = *width;
    r.viewport_height = *height;
  } else {
    page_from_content = true;
    r.viewport_width = width.value_or(300);
    r.viewport_height = height.value_or(150);
  }
  r.viewport_diagonal = std::sqrt((r.viewport_width * r.viewport_width + r.viewport_height * r.viewport_height) / 2);
  // The walk: the root's own style and transform apply to everything.
  Walk w;
  const Computed c = r.compute(root, Inherited{}, 0);
  if (c.display) {
    w.ctm = walker.own_transform(root);
    w.inherited = c.inherited;
    w.opacity = c.opacity;
    walker.walk_children(root, w);
  }
  if (page_from_content) {
    Box2 box;
    for (const Shape& s : doc.shapes) {
      const Box2 b = bounds(s.path);
      if (!b.empty()) {
        box.add({b.x0, b.y0});
        box.add({b.x1, b.y1});
      }
    }
    if (box.empty() || box.x1 <= box.x0 || box.y1 <= box.y0) box = Box2{0, 0, r.viewport_width, r.viewport_height};
    doc.page = box;
    doc.warnings.push_back(printable(doc.source + ":" + std::to_string(root.line) +
                           ": <svg>: no viewBox and no width and height; the page is the shapes' bounding box"));
    if (!width) width = box.x1 - box.x0;
    if (!height) height = box.y1 - box.y0;
  }
  doc.width = *width;
  doc.height = *height;
}

}  // namespace detail

Document parse_svg(std::string_view text, const std::string& source, const ReadOptions& options) {
  if (text.size() > options.max_bytes)
    throw ParseError(source, 0, std::to_string(text.size()) + " bytes; files over " + std::to_string(options.max_bytes) +
                                    " bytes are refused");
  if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f && static_cast<unsigned char>(text[1]) == 0x8b)
    throw ParseError(source, 0, "a gzip-compressed SVG (.svgz); decompress it first (gunzip -c FILE > FILE.svg)");
  if (detail::trim(text).empty()) throw ParseError(source, 0, "the file is empty; not an SVG document");
  Document doc;
  doc.source = source;
  doc.root = detail::parse_xml(text, source, options.max_depth);
  detail::read_document(doc, options);
  return doc;
}

Document read_svg(const std::filesystem::path& path, const ReadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory, expected an SVG file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > options.max_bytes)
    throw ParseError(path.string(), 0,
                     std::to_string(size) + " bytes; files over " + std::to_string(options.max_bytes) + " bytes are refused");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read error");
  return parse_svg(text, path.string(), options);
}

}  // namespace surf2d::svg
