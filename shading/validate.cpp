// Validation of shading drawings: every layer's curves (offset's rules) and
// every region's loops.
#include <cmath>
#include <set>
#include <sstream>

#include "offset/drawing_json.h"
#include "offset/geometry.h"
#include "shading/curve_geometry.h"
#include "shading/drawing.h"
#include "shading/regions.h"

namespace surf2d::shading {
namespace {

std::string fmt(Vec2 p) { return offset::json_io::format_point(p); }

}  // namespace

void validate(const ShadingDrawing& d) {
  const std::string& src = d.source;
  if (d.layers.empty()) throw InputError(src + ": the drawing has no layers");
  for (size_t li = 0; li < d.layers.size(); ++li) {
    const Layer& layer = d.layers[li];
    const std::string lp = d.layers.size() > 1 || !layer.name.empty() ? "$.layers[" + std::to_string(li) + "]" : "$";
    if (!(layer.opacity >= 0 && layer.opacity <= 1))
      throw InputError(src + ": " + lp + ".opacity: must be in [0, 1]");
    if (layer.roles.size() != layer.curves.curves.size())
      throw InputError(src + ": " + lp + ": curve roles do not match the curves");
    const offset::Drawing meshed = layer.meshed();
    if (!meshed.curves.empty()) {
      offset::Drawing copy = meshed;
      copy.source = src;
      offset::validate_drawing(copy);
    }
    // Outlines: the per-point checks, without the crossing rules (an outline
    // may cross itself and anything else; regions fill even-odd).
    for (size_t c = 0; c < layer.curves.curves.size(); ++c) {
      if (layer.roles[c] != CurveRole::Outline) continue;
      const offset::Curve& cv = layer.curves.curves[c].curve;
      const std::string cp = src + ": " + lp + ".curves[" + std::to_string(c) + "]";
      const size_t n = cv.points.size();
      if (n < (cv.closed ? 3u : 2u)) throw InputError(cp + ": too few control points (" + std::to_string(n) + ")");
      if (cv.corner.size() != n) throw InputError(cp + ": corner tags do not match the control points");
      for (size_t i = 0; i < n; ++i) {
        const Vec2 q = cv.points[i];
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || std::fabs(q.x) > 1e15 || std::fabs(q.y) > 1e15)
          throw InputError(cp + ".points[" + std::to_string(i) + "]: coordinates must be finite and within 1e15");
        if (i + 1 < n + (cv.closed ? 1 : 0) && cv.points[(i + 1) % n] == q)
          throw InputError(cp + ".points[" + std::to_string((i + 1) % n) + "]: coincides with the previous control point " +
                           fmt(q) + "; remove one of them");
      }
    }
    const auto& curves = layer.curves.curves;
    for (size_t ri = 0; ri < layer.regions.size(); ++ri) {
      const Region& g = layer.regions[ri];
      const std::string rp = src + ": " + lp + "." + g.label(static_cast<int>(ri));
      if (!(g.opacity >= 0 && g.opacity <= 1)) throw InputError(rp + ": opacity must be in [0, 1]");
      std::set<int> used;
      auto check_loop = [&](const Loop& loop, const std::string& what) {
        if (loop.empty()) throw InputError(rp + ": " + what + " is empty");
        for (size_t k = 0; k < loop.size(); ++k) {
          const CurveRef c = loop[k];
          if (c.curve < 0 || c.curve >= static_cast<int>(curves.size()))
            throw InputError(rp + ": " + what + "[" + std::to_string(k) + "]: curve index " + std::to_string(c.curve) +
                             " out of range");
          if (!used.insert(c.curve).second)
            throw InputError(rp + ": " + what + "[" + std::to_string(k) + "]: " + curves[c.curve].label(c.curve) +
                             " is used twice in this region");
          const offset::Curve& cv = curves[c.curve].curve;
          if (cv.closed && loop.size() > 1)
            throw InputError(rp + ": " + what + "[" + std::to_string(k) + "]: " + curves[c.curve].label(c.curve) +
                             " is closed; a closed curve is a loop by itself (give it alone)");
        }
        const offset::Curve& first = curves[loop[0].curve].curve;
        if (loop.size() == 1 && !first.closed)
          throw InputError(rp + ": " + what + ": " + curves[loop[0].curve].label(loop[0].curve) +
                           " is an open curve; a region needs a closed curve (\"closed\": true) or open curves that "
                           "join end to start into a loop");
        if (loop.size() > 1) {
          for (size_t k = 0; k < loop.size(); ++k) {
            const CurveRef a = loop[k], b = loop[(k + 1) % loop.size()];
            const auto& pa = curves[a.curve].curve.points;
            const auto& pb = curves[b.curve].curve.points;
            const Vec2 end = a.reversed ? pa.front() : pa.back();
            const Vec2 start = b.reversed ? pb.back() : pb.front();
            if (!(end == start))
              throw InputError(rp + ": " + what + ": " + curves[a.curve].label(a.curve) + " ends at " + fmt(end) +
                               " but the next piece " + curves[b.curve].label(b.curve) + " starts at " + fmt(start) +
                               "; the pieces of a loop must join exactly (share the end point; set \"reversed\" "
                               "where a curve runs the other way)");
          }
        }
        const std::vector<Vec2> poly = loop_polyline(layer.curves, loop, 3);
        Box2 box;
        for (Vec2 p : poly) box.add(p);
        const double diag = std::hypot(box.x1 - box.x0, box.y1 - box.y0);
        if (!(std::fabs(offset::signed_area2(poly)) > 1e-9 * diag * diag))
          throw InputError(rp + ": " + what + " encloses no area (its curves run along each other); remove the "
                                              "region or give it a real outline");
      };
      check_loop(g.boundary, "boundary");
      for (size_t h = 0; h < g.holes.size(); ++h) check_loop(g.holes[h], "holes[" + std::to_string(h) + "]");
    }
  }
}

}  // namespace surf2d::shading
