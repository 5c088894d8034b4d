// The shading mode's overlay (ShadingSession::overlay, shading_session.h):
// the curves at their refinement level, the selected curve's control polygon,
// the control points, and (toggles) the control meshes and the P_{i,3}
// fall-off curves.
#include <map>
#include <vector>

#include "shading/curve_geometry.h"
#include "viewer/shading_session.h"

namespace surf2d::viewer {
namespace {

const Rgba kCurveColor{1.0f, 0.85f, 0.1f, 0.95f};
const Rgba kSelectedColor{0.2f, 0.9f, 1.0f, 1.0f};
const Rgba kOutlineColor{0.75f, 0.75f, 0.75f, 0.8f};
const Rgba kMeshColor{0.1f, 0.1f, 0.1f, 0.55f};
const Rgba kFalloffColor{1.0f, 0.3f, 0.6f, 0.9f};
const Rgba kPointColor{1.0f, 1.0f, 1.0f, 1.0f};

}  // namespace

Overlay ShadingSession::overlay(const ShadingOverlayFlags& flags, double pixel) const {
  Overlay o;
  if (!loaded()) return o;
  auto line = [&](Vec2 a, Vec2 b, const Rgba& c) { o.add_line(a, b, c); };
  auto polyline = [&](const std::vector<Vec2>& pts, bool closed, const Rgba& c) { o.add_polyline(pts, closed, c); };
  const auto& layers = drawing().layers;
  for (int l = 0; l < static_cast<int>(layers.size()); ++l) {
    const shading::Layer& layer = layers[l];
    if (flags.meshes || flags.falloff) {
      std::vector<int> mesh_index;
      (void)layer.meshed(&mesh_index);
      for (const offset::ControlMesh& cm : scene_->meshes(l)) {
        const Mesh& m = cm.mesh;
        if (flags.meshes)
          for (int f = 0; f < m.num_faces(); ++f) {
            const int b = m.face_offsets[f], e = m.face_offsets[f + 1];
            for (int k = b; k < e; ++k)
              line(m.positions[m.face_vertices[k]], m.positions[m.face_vertices[k + 1 < e ? k + 1 : b]], kMeshColor);
          }
        if (flags.falloff && cm.rows == 4) {
          // P_{i,3}: row 2 (0-based) of every column, along each strip.
          std::map<int, int> row3;  // column -> vertex
          for (size_t v = 0; v < cm.vertex_row.size(); ++v)
            if (cm.vertex_row[v] == 2) row3.emplace(cm.vertex_column[v], static_cast<int>(v));
          for (const auto& strip : cm.strips) {
            std::vector<Vec2> pts;
            for (int k = 0; k < strip.count; ++k) {
              const auto it = row3.find(strip.first + k);
              if (it != row3.end()) pts.push_back(m.positions[it->second]);
            }
            polyline(pts, strip.closed, kFalloffColor);
          }
        }
      }
    }
    const std::vector<int>& levels = scene_->curve_levels(l);
    for (int c = 0; c < static_cast<int>(layer.curves.curves.size()); ++c) {
      offset::Curve curve = layer.curves.curves[c].curve;
      const bool selected = selection_.any() && selection_.layer == l && selection_.curve == c;
      if (selected && preview_) curve.points[preview_->point] = preview_->to;
      const bool outline = layer.roles[c] == shading::CurveRole::Outline;
      if (flags.curves || selected) {
        const int lev = c < static_cast<int>(levels.size()) ? levels[c] : 3;
        polyline(shading::limit_polyline(curve, lev), curve.closed,
                 selected ? kSelectedColor : outline ? kOutlineColor : kCurveColor);
      }
      if (selected) polyline(curve.points, curve.closed, Rgba{kSelectedColor[0], kSelectedColor[1], kSelectedColor[2], 0.5f});
      if (flags.points || selected)
        for (int i = 0; i < static_cast<int>(curve.points.size()); ++i) {
          const bool sel_point = selected && selection_.point == i;
          o.points.push_back(curve.points[i]);
          o.point_colors.push_back(sel_point ? kSelectedColor : curve.corner[i] ? Rgba{1, 0.5f, 0.1f, 1} : kPointColor);
          o.point_sizes.push_back(sel_point ? 11.0f : selected ? 8.0f : 6.0f);
        }
    }
  }
  (void)pixel;
  return o;
}

}  // namespace surf2d::viewer
