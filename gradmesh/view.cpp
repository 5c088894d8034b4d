#include "gradmesh/view.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "subdivide/refine.h"

namespace surf2d {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

template <class Points>
View view_of_points(const Points& points, const char* what) {
  if (points.empty()) throw ArgumentError(std::string("default_view: the ") + what + " has no vertices");
  Box2 box;
  for (const Vec2& p : points) box.add(p);
  return view_of_box(box);
}

}  // namespace

View view_of_box(const Box2& box, double margin) {
  if (box.empty() || !std::isfinite(box.x0) || !std::isfinite(box.x1) || !std::isfinite(box.y0) ||
      !std::isfinite(box.y1) || !std::isfinite(margin) || margin < 0)
    throw ArgumentError("view_of_box: box [" + num(box.x0) + ", " + num(box.x1) + "] x [" + num(box.y0) +
                        ", " + num(box.y1) + "] with margin " + num(margin) +
                        " is empty or not finite");
  double w = box.x1 - box.x0, h = box.y1 - box.y0;
  // A degenerate extent borrows the other one so that the view is never empty.
  double mx = margin * w, my = margin * h;
  if (w == 0) mx = h > 0 ? std::fmax(margin, 0.05) * h : 1.0;
  if (h == 0) my = w > 0 ? std::fmax(margin, 0.05) * w : 1.0;
  return {box.x0 - mx, box.y0 - my, box.x1 + mx, box.y1 + my};
}

View default_view(const Mesh& mesh) { return view_of_points(mesh.positions, "mesh"); }
View default_view(const RefinedMesh& mesh) { return view_of_points(mesh.positions, "refined mesh"); }

void validate_view(const View& v) {
  if (!std::isfinite(v.x0) || !std::isfinite(v.y0) || !std::isfinite(v.x1) || !std::isfinite(v.y1) ||
      !(v.x0 < v.x1) || !(v.y0 < v.y1) || !std::isfinite(v.x1 - v.x0) || !std::isfinite(v.y1 - v.y0))
    throw ArgumentError("view (x0 " + num(v.x0) + ", y0 " + num(v.y0) + ", x1 " + num(v.x1) + ", y1 " +
                        num(v.y1) + ") must be finite with x0 < x1 and y0 < y1");
}

void validate_size(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide ||
      static_cast<long long>(width) * height > kMaxImagePixels)
    throw ArgumentError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                        " is out of range: width and height must be in 1.." + std::to_string(kMaxImageSide) +
                        " and width * height at most " + std::to_string(kMaxImagePixels));
}

ImageSize resolve_size(const View& view, std::optional<int> width, std::optional<int> height) {
  validate_view(view);
  const double aspect = (view.x1 - view.x0) / (view.y1 - view.y0);  // width / height
  auto fit = [](double v) -> int {
    if (!(v < 1e9)) return 1 << 30;  // huge: rejected by validate_size
    return std::max(1, static_cast<int>(std::lround(v)));
  };
  ImageSize s;
  if (width && height) {
    s = {*width, *height};
  } else if (width) {
    if (*width < 1) validate_size(*width, 1);
    s = {*width, fit(*width / aspect)};
  } else if (height) {
    if (*height < 1) validate_size(1, *height);
    s = {fit(*height * aspect), *height};
  } else if (aspect >= 1) {
    s = {kDefaultImageSide, fit(kDefaultImageSide / aspect)};
  } else {
    s = {fit(kDefaultImageSide * aspect), kDefaultImageSide};
  }
  validate_size(s.width, s.height);
  return s;
}

Vec2 pixel_center(const View& v, int width, int height, int col, int row) {
  return {v.x0 + (col + 0.5) * (v.x1 - v.x0) / width, v.y0 + (row + 0.5) * (v.y1 - v.y0) / height};
}

Vec2 to_pixel(const View& v, int width, int height, Vec2 p) {
  return {(p.x - v.x0) * width / (v.x1 - v.x0), (p.y - v.y0) * height / (v.y1 - v.y0)};
}

}  // namespace surf2d
