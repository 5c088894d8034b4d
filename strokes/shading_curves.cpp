#include "strokes/shading_curves.h"

#include <cmath>

#include "core/errors.h"

namespace surf2d::strokes {

shading::ShadingDrawing shading_curves(const Result& result, int width, int height, const ShadingCurveOptions& o) {
  if (!(o.height >= 0) || !std::isfinite(o.height)) throw ArgumentError("shading curves: the height must be >= 0");
  if (!(o.extent >= 0) || !std::isfinite(o.extent)) throw ArgumentError("shading curves: the extent must be >= 0");
  const cornsweet::Result& r = result.r;
  if (r.curves.curves.empty())
    throw InputError("no edge stroke found an edge: there are no curves to use as shading curves");
  if (r.drawing.curves.size() != r.curves.curves.size())
    throw InputError("the sides of the curves are not decided with lambda 0: set lambda > 0 first");
  const double extent = o.extent > 0 ? o.extent : 0.03 * std::hypot(width, height);
  offset::Drawing d;
  d.profile = offset::Profile::Shading;
  d.domain = Box2{0, 0, double(width), double(height)};
  d.source = "shading curves";
  for (const offset::DrawingCurve& c : r.drawing.curves) {
    offset::DrawingCurve s;
    s.name = c.name;
    s.curve = c.curve;
    s.kind = c.kind;
    s.ends = c.ends;
    for (int side = 0; side < 2; ++side) {
      s.attributes[side].resize(c.attributes[side].size());
      for (std::size_t i = 0; i < c.attributes[side].size(); ++i) {
        const offset::SideAttributes& from = c.attributes[side][i];
        offset::SideAttributes& to = s.attributes[side][i];  // the §5.4 bevel
        const double sign = from.height > 0 ? 1 : from.height < 0 ? -1 : 0;
        const bool faded = from.extent == 0;
        to.height = faded ? 0 : sign * o.height;
        to.extent = faded ? 0 : extent;
      }
    }
    d.curves.push_back(std::move(s));
  }
  shading::ShadingDrawing sd;
  sd.source = "shading curves";
  sd.domain = d.domain;
  sd.default_extent = extent;
  shading::Layer layer;
  layer.name = "edges";
  layer.roles.assign(d.curves.size(), shading::CurveRole::Curve);
  layer.curves = std::move(d);
  sd.layers.push_back(std::move(layer));
  return sd;
}

}  // namespace surf2d::strokes
