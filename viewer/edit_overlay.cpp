// The overlay drawn over the surface (detail/viewer.h): the edit level's
// wireframe and vertex markers, the weight handles of level 0, the selection
// and the folded faces, kept in step with the document by local updates.
#include <algorithm>
#include <array>
#include <vector>

#include "core/color.h"
#include "viewer/detail/viewer.h"

namespace surf2d::viewer::detail {
namespace {

Rgba srgb_rgba(const std::array<double, 3>& working, ColorSpace space, float alpha = 1.0f) {
  const auto s = working_to_srgb(working, space);
  return {static_cast<float>(std::clamp(s[0], 0.0, 1.0)), static_cast<float>(std::clamp(s[1], 0.0, 1.0)),
          static_cast<float>(std::clamp(s[2], 0.0, 1.0)), alpha};
}

}  // namespace

// The overlay's layout: lines = [wireframe edges of the edit level][weight
// handles]; points = [vertex markers][weight handles][2 selection markers,
// invisible without a selection]; triangles = fold highlights. After a
// geometry change only the primitives around the edit level's changed
// vertices are rebuilt (found by comparing with the values last shown).
void Viewer::build_overlay() {
  const EditEvaluator& e = doc_.eval();
  const ColorSpace space = doc_.control().space;
  const Level& L = e.topology(edit_level_);
  const auto& P = e.positions(edit_level_);
  const auto& C = e.colors(edit_level_);
  const bool markers = show_wire_ && L.num_vertices <= kMaxMarkers;
  const bool handles = show_weights_ && edit_level_ == 0;
  const OverlayKey key{edit_level_,   show_wire_,    handles,
                       show_folds_,   markers,       L.num_vertices,
                       L.num_edges(), markers && edit_level_ == 0 ? doc_.control().corners : std::map<int, double>{}};
  std::vector<int> edited;
  for (auto it = doc_.edits().vertices.lower_bound({edit_level_, 0});
       it != doc_.edits().vertices.end() && it->first.first == edit_level_; ++it)
    if (it->first.second < L.num_vertices) edited.push_back(it->first.second);  // skipped edits may lie beyond
  const Rgba line{0.08f, 0.08f, 0.08f, 0.75f};
  Overlay& o = overlay_;
  auto marker = [&](int v) {
    o.points[v] = P[v];
    o.point_colors[v] = srgb_rgba(C[v], space);
    // Corners of level 0 (corner sharpness > 0) are the largest markers.
    o.point_sizes[v] = key.corners.count(v) ? 13.0f : std::binary_search(edited.begin(), edited.end(), v) ? 10.0f : 7.0f;
  };
  // The first step's edge points: P = a + (d_ab / 2)(b - a) (§6.3.1).
  auto set_handle = [&](int ed, std::vector<int>* lines, std::vector<int>* points) {
    const Mesh& m = doc_.control();
    const auto& P0 = e.positions(0);
    const auto& C0 = e.colors(0);
    const Level& L0 = e.topology(0);
    for (int side = 0; side < 2; ++side) {
      const int a = L0.edge_verts[2 * ed + side], b = L0.edge_verts[2 * ed + 1 - side];
      const Vec2 h = P0[a] + (m.weight(a, b) / 2) * (P0[b] - P0[a]);
      const int li = overlay_handle_lines_ + 2 * ed + side, pi = overlay_handle_points_ + 2 * ed + side;
      o.line_points[2 * li] = P0[a];
      o.line_points[2 * li + 1] = h;
      o.points[pi] = h;
      o.point_colors[pi] = srgb_rgba(C0[a], space);
      if (lines) lines->push_back(li);
      if (points) points->push_back(pi);
    }
  };
  auto set_handles = [&](std::vector<int>* lines, std::vector<int>* points) {
    for (int ed = 0; ed < e.topology(0).num_edges(); ++ed) set_handle(ed, lines, points);
    overlay_weights_ = doc_.control().weights;
  };
  auto set_selection = [&] {
    const int s = overlay_selection_points_;
    if (s < 0) return;
    const bool on = selected_ >= 0 && selected_ < L.num_vertices;
    o.points[s] = on ? P[selected_] : Vec2{};
    o.point_colors[s] = on ? Rgba{1, 1, 1, 1} : Rgba{0, 0, 0, 0};
    o.point_sizes[s] = on ? 18.0f : 1.0f;
    o.points[s + 1] = on ? P[selected_] : Vec2{};
    o.point_colors[s + 1] = on ? srgb_rgba(C[selected_], space) : Rgba{0, 0, 0, 0};
    o.point_sizes[s + 1] = on ? 12.0f : 1.0f;
  };
  auto set_folds = [&] {
    o.triangle_points.clear();
    o.triangle_colors.clear();
    if (!show_folds_ || !folds_valid_) return;
    const Rgba red{1.0f, 0.1f, 0.1f, 0.55f};
    const Level& F = e.topology(e.levels());
    const auto& R = e.result_positions();
    for (int f : folds_.folds()) {
      if (f < 0 || f >= F.num_faces()) continue;
      const int b = F.face_offsets[f], n = F.face_offsets[f + 1] - b;
      for (int i = 1; i + 1 < n; ++i)
        for (int c : {0, i, i + 1}) {
          o.triangle_points.push_back(R[F.face_verts[b + c]]);
          o.triangle_colors.push_back(red);
        }
    }
  };

  if (overlay_valid_ && key == overlay_key_ && overlay_positions_.size() == P.size()) {
    std::vector<int> changed;  // the edit level's vertices shown by the wireframe and markers
    for (size_t v = 0; (show_wire_ || handles) && v < P.size(); ++v)
      if (!(P[v] == overlay_positions_[v]) || C[v] != overlay_colors_[v]) {
        changed.push_back(static_cast<int>(v));
        overlay_positions_[v] = P[v];
        overlay_colors_[v] = C[v];
      }
    if (changed.size() * 4 <= P.size()) {
      std::vector<int> lines, points;
      if (show_wire_)
        for (int v : changed)
          for (int ed : L.edges_of(v)) {
            o.line_points[2 * ed] = P[L.edge_verts[2 * ed]];
            o.line_points[2 * ed + 1] = P[L.edge_verts[2 * ed + 1]];
            lines.push_back(ed);
          }
      if (markers) {
        std::vector<int> m = changed;
        m.insert(m.end(), edited.begin(), edited.end());
        m.insert(m.end(), overlay_edited_.begin(), overlay_edited_.end());
        for (int v : m) {
          marker(v);
          points.push_back(v);
        }
      }
      if (handles && doc_.control().weights != overlay_weights_) {
        set_handles(&lines, &points);
      } else if (handles) {  // edit level 0: the handles on the edges of changed vertices
        for (int v : changed)
          for (int ed : L.edges_of(v)) set_handle(ed, &lines, &points);
      }
      set_selection();
      if (overlay_selection_points_ >= 0)
        points.insert(points.end(), {overlay_selection_points_, overlay_selection_points_ + 1});
      set_folds();
      overlay_edited_ = std::move(edited);
      renderer_->update_overlay(o, lines, points);
      return;
    }
  }
  // Full build.
  o = Overlay{};
  overlay_key_ = key;
  overlay_positions_ = P;
  overlay_colors_ = C;
  overlay_edited_ = edited;
  overlay_handle_lines_ = show_wire_ ? L.num_edges() : 0;
  const int handle_count = handles ? 2 * e.topology(0).num_edges() : 0;
  overlay_handle_points_ = markers ? L.num_vertices : 0;
  overlay_selection_points_ = show_wire_ ? overlay_handle_points_ + handle_count : -1;
  const size_t nl = static_cast<size_t>(overlay_handle_lines_ + handle_count);
  const size_t np = static_cast<size_t>(overlay_handle_points_ + handle_count + (show_wire_ ? 2 : 0));
  o.line_points.resize(2 * nl);
  o.line_colors.assign(2 * nl, line);
  o.points.resize(np);
  o.point_colors.resize(np);
  o.point_sizes.assign(np, 8.0f);
  if (show_wire_)
    for (int ed = 0; ed < L.num_edges(); ++ed) {
      o.line_points[2 * ed] = P[L.edge_verts[2 * ed]];
      o.line_points[2 * ed + 1] = P[L.edge_verts[2 * ed + 1]];
    }
  for (size_t i = 2 * static_cast<size_t>(overlay_handle_lines_); i < o.line_colors.size(); ++i)
    o.line_colors[i] = {1, 1, 1, 0.9f};
  if (markers)
    for (int v = 0; v < L.num_vertices; ++v) marker(v);
  if (handles) set_handles(nullptr, nullptr);
  set_selection();
  set_folds();
  overlay_valid_ = true;
  renderer_->set_overlay(o);
}

}  // namespace surf2d::viewer::detail
