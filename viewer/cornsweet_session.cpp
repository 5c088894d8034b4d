#include "viewer/cornsweet_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/atomic_file.h"
#include "core/color.h"
#include "core/errors.h"
#include "photo/io.h"
#include "shading/drawing.h"
#include "svg/document.h"

namespace surf2d::viewer {

const char* brush_role_name(BrushRole r) {
  switch (r) {
    case BrushRole::Edge: return "edge";
    case BrushRole::Barrier: return "barrier";
    case BrushRole::TextureRaise: return "raise";
    case BrushRole::TextureLower: return "lower";
  }
  return "?";
}

bool parse_brush_role(const std::string& s, BrushRole* role) {
  if (s == "edge") *role = BrushRole::Edge;
  else if (s == "barrier") *role = BrushRole::Barrier;
  else if (s == "texture" || s == "raise" || s == "texture-raise") *role = BrushRole::TextureRaise;
  else if (s == "lower" || s == "texture-lower") *role = BrushRole::TextureLower;
  else return false;
  return true;
}

namespace {

const char* role_color(BrushRole r) {
  switch (r) {
    case BrushRole::Edge: return "#00ff00";
    case BrushRole::Barrier: return "#ff0000";
    case BrushRole::TextureRaise: return "#ffffff";
    case BrushRole::TextureLower: return "#0000ff";
  }
  return "#00ff00";
}

BrushRole brush_role_of(const strokes::Stroke& s) {
  switch (s.role) {
    case strokes::Role::Edge: return BrushRole::Edge;
    case strokes::Role::Barrier: return BrushRole::Barrier;
    case strokes::Role::Texture: return s.strength < 0 ? BrushRole::TextureLower : BrushRole::TextureRaise;
  }
  return BrushRole::Edge;
}

double round_centi(double v) { return std::round(v * 100) / 100; }

std::string svg_header(int w, int h) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(w) + "\" height=\"" +
         std::to_string(h) + "\" viewBox=\"0 0 " + std::to_string(w) + " " + std::to_string(h) + "\">\n";
}

}  // namespace

std::string painted_stroke_svg(const PaintedStroke& s) {
  std::string d;
  char buf[96];
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.2f %.2f", i == 0 ? "M " : " L ", s.points[i].x, s.points[i].y);
    d += buf;
  }
  if (s.points.size() == 1) {
    std::snprintf(buf, sizeof buf, " L %.2f %.2f", s.points[0].x, s.points[0].y);  // a dab: a disc
    d += buf;
  }
  std::snprintf(buf, sizeof buf, "%.2f", s.width);
  return std::string("<path d=\"") + d + "\" fill=\"none\" stroke=\"" + role_color(s.role) + "\" stroke-width=\"" +
         buf + "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>\n";
}

std::string pixel_stroke_svg(const strokes::Stroke& s, int width) {
  std::string d;
  char buf[96];
  const auto& px = s.pixels;
  for (std::size_t i = 0; i < px.size();) {
    std::size_t j = i + 1;
    while (j < px.size() && px[j] == px[j - 1] + 1 && px[j] / width == px[i] / width) ++j;
    std::snprintf(buf, sizeof buf, "%sM%d %dh%dv1h%dz", d.empty() ? "" : " ", px[i] % width, px[i] / width,
                  static_cast<int>(j - i), -static_cast<int>(j - i));
    d += buf;
    i = j;
  }
  const BrushRole r = brush_role_of(s);
  std::string attrs = std::string(" data-surf2d-role=\"") + strokes::role_name(s.role) + "\"";
  std::string fill = role_color(r);
  if (s.role == strokes::Role::Edge) fill = to_hex_color(s.color);
  if (s.role == strokes::Role::Texture) {
    std::snprintf(buf, sizeof buf, "%.17g", s.strength);
    attrs += std::string(" data-surf2d-strength=\"") + buf + "\"";
  }
  return "<path d=\"" + d + "\" fill=\"" + fill + "\" fill-rule=\"nonzero\"" + attrs + "/>\n";
}

struct CornsweetSession::Entry {
  strokes::Stroke stroke;
  std::string svg;
};

CornsweetSession::CornsweetSession() = default;
CornsweetSession::~CornsweetSession() = default;
CornsweetSession::CornsweetSession(CornsweetSession&&) noexcept = default;
CornsweetSession& CornsweetSession::operator=(CornsweetSession&&) noexcept = default;

namespace {

strokes::Options pipeline_options(const CornsweetSettings& s) {
  strokes::Options o;
  o.cornsweet.surface.lambda = s.lambda;
  o.cornsweet.surface.extent = s.sigma;
  o.cornsweet.surface.weight = s.weight;
  o.cornsweet.threads = s.threads;
  o.channel = s.channel;
  return o;
}

void check_settings(const CornsweetSettings& s) {
  if (!(s.lambda >= 0) || !std::isfinite(s.lambda)) throw ArgumentError("lambda must be a number >= 0");
  if (!(s.sigma > 0)) throw ArgumentError("sigma must be > 0 pixels (or inf)");
  if (!(s.weight > 0) || !std::isfinite(s.weight)) throw ArgumentError("the weight w must be a number > 0");
}

}  // namespace

MemoryEstimate CornsweetSession::memory_estimate(int width, int height) {
  const double pixels = double(width) * height;
  MemoryEstimate e;
  e.add("the viewer", 160.0 * 1024 * 1024);
  e.add("the Cornsweet pipeline on a " + std::to_string(width) + " x " + std::to_string(height) + " photo (" +
            std::to_string(static_cast<int>(kBytesPerPixel)) + " B per pixel)",
        pixels * kBytesPerPixel);
  return e;
}

void CornsweetSession::open(const std::string& photo_path, const std::string& strokes_path,
                            const CornsweetSettings& s) {
  check_settings(s);
  {
    // the memory guard, from the header alone (the commands' rule, core/memory_limit.h)
    const photo::PhotoInfo info = photo::probe_photo(photo_path);
    const MemoryEstimate e = memory_estimate(info.width, info.height);
    const double limit = memory_limit();
    if (e.bytes() > limit)
      throw InputError(photo_path + ": the Cornsweet viewer would need about " + format_bytes(e.bytes()) +
                       " of memory for it (" + e.breakdown() + "), more than the limit of " + format_bytes(limit) +
                       memory_limit_source() +
                       "; open a smaller copy of the photo (half its width and height needs a quarter of the "
                       "memory), or set SURF2D_MEMORY_LIMIT higher if the machine has the memory");
  }
  Warnings warnings;
  photo::Photo p = photo::read_photo(photo_path, {}, &warnings);
  photo::apply_orientation(p);
  CornsweetSession next;
  next.photo_ = std::move(p);
  next.photo_path_ = photo_path;
  next.settings_ = s;
  if (!strokes_path.empty()) next.state_.opened = next.read_stroke_file(strokes_path);
  next.pipeline_ = std::make_unique<strokes::Pipeline>(next.photo_, pipeline_options(s));
  *this = std::move(next);
}


std::vector<std::shared_ptr<const CornsweetSession::Entry>> CornsweetSession::read_stroke_file(
    const std::string& path) const {
  const strokes::StrokeSet set = strokes::read_strokes(path, photo_.width, photo_.height, 4.0 * photo_.pixel_count());
  std::vector<std::shared_ptr<const Entry>> out;
  for (const strokes::Stroke& st : set.strokes) {
    auto e = std::make_shared<Entry>();
    e->stroke = st;
    e->svg = pixel_stroke_svg(st, photo_.width);
    out.push_back(std::move(e));
  }
  return out;
}

void CornsweetSession::load_strokes(const std::string& path) {
  auto opened = read_stroke_file(path);
  push_undo();
  state_.opened = std::move(opened);
  state_.painted.clear();
  state_.painted_entries.clear();
  strokes_dirty_ = false;
}

std::shared_ptr<const CornsweetSession::Entry> CornsweetSession::entry_of(const PaintedStroke& s) const {
  auto e = std::make_shared<Entry>();
  e->svg = painted_stroke_svg(s);
  const std::string text = svg_header(photo_.width, photo_.height) + e->svg + "</svg>\n";
  strokes::StrokeSet set;
  try {
    set = strokes::svg_strokes(svg::parse_svg(text, "painted stroke"), photo_.width, photo_.height);
  } catch (const InputError&) {
    throw ArgumentError("the stroke covers no pixel of the photo; paint on the photo");
  }
  if (set.strokes.size() != 1) throw ArgumentError("the stroke covers no pixel of the photo; paint on the photo");
  e->stroke = std::move(set.strokes[0]);
  return e;
}

void CornsweetSession::add_stroke(PaintedStroke s) {
  if (!loaded()) throw ArgumentError("no photo is open");
  if (s.points.empty()) throw ArgumentError("a stroke needs at least one point");
  if (!(s.width >= 1) || !(s.width <= 0.5 * std::hypot(photo_.width, photo_.height)) || !std::isfinite(s.width))
    throw ArgumentError("the brush width must be from 1 px to half the photo's diagonal");
  s.width = round_centi(s.width);
  for (Vec2& p : s.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw ArgumentError("a stroke point is not a number");
    p = {round_centi(p.x), round_centi(p.y)};
  }
  auto e = entry_of(s);
  push_undo();
  state_.painted.push_back(std::move(s));
  state_.painted_entries.push_back(std::move(e));
  strokes_dirty_ = true;
}

int CornsweetSession::erase(Vec2 at, double radius) {
  if (!loaded()) return 0;
  const int W = photo_.width, H = photo_.height;
  auto touches = [&](const Entry& e) {
    const int x0 = std::max(0, static_cast<int>(std::floor(at.x - radius))),
              x1 = std::min(W - 1, static_cast<int>(std::ceil(at.x + radius)));
    const int y0 = std::max(0, static_cast<int>(std::floor(at.y - radius))),
              y1 = std::min(H - 1, static_cast<int>(std::ceil(at.y + radius)));
    const auto& st = e.stroke;
    if (x1 < st.x0 || x0 >= st.x1 || y1 < st.y0 || y0 >= st.y1) return false;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - at.x, dy = y + 0.5 - at.y;
        if (dx * dx + dy * dy > radius * radius) continue;
        if (std::binary_search(st.pixels.begin(), st.pixels.end(), static_cast<std::int32_t>(y * W + x))) return true;
      }
    return false;
  };
  State next = state_;
  int removed = 0;
  for (std::size_t i = next.opened.size(); i-- > 0;)
    if (touches(*next.opened[i])) next.opened.erase(next.opened.begin() + static_cast<std::ptrdiff_t>(i)), ++removed;
  for (std::size_t i = next.painted.size(); i-- > 0;)
    if (touches(*next.painted_entries[i])) {
      next.painted.erase(next.painted.begin() + static_cast<std::ptrdiff_t>(i));
      next.painted_entries.erase(next.painted_entries.begin() + static_cast<std::ptrdiff_t>(i));
      ++removed;
    }
  if (removed) {
    push_undo();
    state_ = std::move(next);
    strokes_dirty_ = true;
  }
  return removed;
}

void CornsweetSession::push_undo() {
  undo_.push_back(state_);
  redo_.clear();
}

bool CornsweetSession::undo() { return step(undo_, redo_); }

bool CornsweetSession::redo() { return step(redo_, undo_); }

bool CornsweetSession::step(std::vector<State>& from, std::vector<State>& to) {
  if (from.empty()) return false;
  to.push_back(std::move(state_));
  state_ = std::move(from.back());
  from.pop_back();
  strokes_dirty_ = true;
  return true;
}

int CornsweetSession::stroke_count() const {
  return static_cast<int>(state_.opened.size() + state_.painted_entries.size());
}

int CornsweetSession::count(strokes::Role role) const {
  int n = 0;
  for (const auto& e : state_.opened) n += e->stroke.role == role;
  for (const auto& e : state_.painted_entries) n += e->stroke.role == role;
  return n;
}

strokes::StrokeSet CornsweetSession::stroke_set() const {
  strokes::StrokeSet set;
  set.width = photo_.width;
  set.height = photo_.height;
  set.source = "the strokes";
  for (const auto& e : state_.opened) set.strokes.push_back(e->stroke);
  for (const auto& e : state_.painted_entries) set.strokes.push_back(e->stroke);
  return set;
}

std::string CornsweetSession::strokes_svg() const {
  std::string s = svg_header(photo_.width, photo_.height);
  s += "<!-- surf2d view --cornsweet: edge (green), barrier (red), texture raise (white) / lower (blue) strokes; "
       "surf2d cornsweet PHOTO -o OUT --strokes THIS.svg -->\n";
  for (const auto& e : state_.opened) s += e->svg;
  for (const auto& e : state_.painted_entries) s += e->svg;
  return s + "</svg>\n";
}

void CornsweetSession::set_settings(const CornsweetSettings& s) {
  check_settings(s);
  if (loaded() && (s.channel == strokes::Channel::Chroma || s.channel == strokes::Channel::Saturation) &&
      photo_.color_channels() != 3)
    throw ArgumentError(photo_path_ + " is grey: it has no " + strokes::channel_name(s.channel) +
                        " to enhance; use luminance (or grey)");
  settings_ = s;
}

const strokes::PipelineUpdate& CornsweetSession::update() {
  if (!loaded()) throw ArgumentError("no photo is open");
  try {
    pipeline_->set_options(pipeline_options(settings_));
    result_ = &pipeline_->run(stroke_set());
  } catch (const ArgumentError&) {
    result_ = nullptr;
    throw;
  } catch (const Error& e) {
    result_ = nullptr;
    throw InputError(photo_path_ + ": the Cornsweet pipeline failed on the strokes: " + e.what() +
                     " (move or erase the last stroke; please report it with the photo and the saved strokes)");
  }
  return pipeline_->last_update();
}

const strokes::Result& CornsweetSession::result() const {
  if (!result_) throw ArgumentError("no result yet");
  return *result_;
}

void CornsweetSession::save_strokes(const std::string& path) {
  if (path.empty()) throw ArgumentError("give a file name to save the strokes to (an .svg)");
  write_bytes_atomic(path, strokes_svg());
  strokes_dirty_ = false;
}

void CornsweetSession::save_result(const std::string& path) {
  if (path.empty()) throw ArgumentError("give a file name to save the result to (.png, .jpg or .tif)");
  if (!result_) update();
  photo::write_photo(result().r.output, path, photo::WriteOptions{});
}

void CornsweetSession::export_shading_curves(const std::string& path, const strokes::ShadingCurveOptions& options) {
  if (path.empty()) throw ArgumentError("give a file name to write the shading curves to (a .json drawing)");
  if (!result_) update();
  shading::ShadingDrawing d = strokes::shading_curves(result(), photo_.width, photo_.height, options);
  d.source = path;
  shading::write_drawing(d, path);
}

std::vector<std::uint8_t> CornsweetSession::stroke_roles() const {
  std::vector<std::uint8_t> m(photo_.pixel_count(), 0);
  auto paint = [&](const Entry& e) {
    const auto v = static_cast<std::uint8_t>(1 + static_cast<int>(brush_role_of(e.stroke)));
    for (std::int32_t p : e.stroke.pixels) m[static_cast<std::size_t>(p)] = v;
  };
  for (const auto& e : state_.opened) paint(*e);
  for (const auto& e : state_.painted_entries) paint(*e);
  return m;
}

}  // namespace surf2d::viewer
