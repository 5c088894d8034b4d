#pragma once
// OpenGL 3.3 core drawing for the viewer: the refined surface with the CPU
// rasteriser's colour pipeline (gradmesh/rasterize.h: the same triangulation
// of faces, working-space colours interpolated linearly across each triangle
// and converted to sRGB per fragment with core/color.h's formulas,
// later faces drawn over earlier ones), plus overlays (lines, flat triangles,
// round points). Needs a current OpenGL 3.3 core context (GLEW initialised).
//
// Interactive updates are local: update_surface() uploads only the changed
// vertices (glBufferSubData over runs) and marks the screen region their
// triangles covered before and after the change; draw_cached() then redraws
// only that rectangle of the cached picture (glScissor), with the triangles
// that intersect it in their original order (found through a tile grid over
// the mesh), and the overlays clipped to it.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/color.h"
#include "core/types.h"
#include "gradmesh/image.h"
#include "gradmesh/view.h"
#include "subdivide/refine.h"
#include "viewer/tile_grid.h"

namespace surf2d::viewer {

using Rgba = std::array<float, 4>;

/// Overlay geometry, rebuilt by the viewer when its content changes.
struct Overlay {
  std::vector<Vec2> line_points;      ///< pairs: GL_LINES
  std::vector<Rgba> line_colors;      ///< one per line point
  std::vector<Vec2> triangle_points;  ///< triples: filled, blended
  std::vector<Rgba> triangle_colors;
  std::vector<Vec2> points;  ///< round markers
  std::vector<Rgba> point_colors;
  std::vector<float> point_sizes;  ///< diameter in pixels
  void clear() { *this = Overlay{}; }
  /// A line from a to b in colour c.
  void add_line(Vec2 a, Vec2 b, const Rgba& c) {
    line_points.push_back(a);
    line_points.push_back(b);
    line_colors.push_back(c);
    line_colors.push_back(c);
  }
  /// The lines between consecutive points, and back to the first if `closed`
  /// (with more than two points).
  void add_polyline(const std::vector<Vec2>& pts, bool closed, const Rgba& c) {
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) add_line(pts[k], pts[k + 1], c);
    if (closed && pts.size() > 2) add_line(pts.back(), pts.front(), c);
  }
};

struct DrawFlags {
  bool surface = true;
  bool overlay = true;
  bool clear = true;  ///< false: draw over what the framebuffer holds (draw() only)
  Rgba background{0, 0, 0, 0};
};

/// A surface by reference: positions and working-space colours per vertex,
/// faces in CSR form (the spans must stay valid during the call only).
struct SurfaceData {
  std::span<const Vec2> positions;
  std::span<const std::array<double, 3>> colors;
  std::span<const int> face_offsets, face_vertices;
  ColorSpace space = ColorSpace::Lab;
  /// Subtracted from positions before their conversion to float (a new
  /// topology only). Give one that does not depend on edits (e.g. the control
  /// mesh's centre) so that a picture does not depend on the edit history;
  /// none: the centre of the positions' bounding box.
  std::optional<Vec2> origin;
  static SurfaceData of(const RefinedMesh& m) {
    return {m.positions, m.colors, m.face_offsets, m.face_vertices, m.space, std::nullopt};
  }
};

/// What the last draw_cached() did (for the viewer's readout and benchmarks).
struct RedrawStats {
  enum class Kind { None, Full, Partial } kind = Kind::None;
  int x = 0, y = 0, width = 0, height = 0;  ///< redrawn rectangle (pixels, top-left origin)
  long long triangles = 0;                  ///< surface triangles drawn
  long long uploaded_vertices = 0;          ///< vertices uploaded since the previous draw
};

class Renderer {
 public:
  /// Compiles the shaders (viewer/shaders/*.glsl). Throws GlError with the
  /// GL info log on failure.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads the whole surface (triangulated as the rasteriser does) and
  /// rebuilds the vertex -> triangle table and the tile grid. With
  /// same_topology (faces unchanged since the last call) the index buffer is
  /// kept. Invalidates the cached picture. O(triangles). Throws GlError
  /// when OpenGL fails (e.g. out of GPU memory).
  void set_surface(const SurfaceData& surface, bool same_topology = false);
  void set_surface(const RefinedMesh& mesh, bool same_topology = false) {
    set_surface(SurfaceData::of(mesh), same_topology);
  }
  /// Local update after a change of the vertices `positions` and `colors`
  /// (sorted, unique ids; `surface` has the topology of the last
  /// set_surface()): uploads only those vertices (and the centroids of the
  /// n-gons around them), and marks for draw_cached() the region their
  /// triangles cover before and after. O(triangles around the changed
  /// vertices); falls back to set_surface(surface, true) when the topology
  /// does not match or most vertices changed.
  void update_surface(const SurfaceData& surface, std::span<const int> positions, std::span<const int> colors);
  /// The vertices of `surface` (same topology as the last set_surface())
  /// whose uploaded data (float position and colour) would change: for
  /// updates whose extent is unknown. Nothing when the vertex count differs
  /// from the last upload. O(vertices).
  std::optional<std::vector<int>> changed_vertices(const SurfaceData& surface) const;
  /// Uploads the whole overlay. When the layer sizes are those of the last
  /// upload, only the changed primitives (compared one by one) are marked
  /// for redraw; otherwise the changed set (sorted comparison) when the layers
  /// are small, else the whole picture. O(overlay).
  void set_overlay(Overlay overlay);
  /// The overlay changed at most in the line primitives `lines` and the
  /// points `points` (indices, any order; primitives listed but unchanged are
  /// skipped), and in its triangle layer (any size, compared as a set): same
  /// line and point counts as the last upload, else set_overlay(overlay).
  /// Uploads and marks only what changed. O(listed + triangle layer).
  void update_overlay(const Overlay& overlay, std::span<const int> lines, std::span<const int> points);
  /// Number of surface triangle indices uploaded (3 per triangle).
  long long surface_triangles() const { return surface_indices_; }

  /// Draws everything into the currently bound framebuffer (viewport width x height).
  void draw(const View& view, int width, int height, const DrawFlags& flags);
  /// Keeps the picture in a cached framebuffer and copies it to the default
  /// framebuffer. The cache is redrawn whole when the view, size, flags or
  /// topology changed, or when the region marked by update_surface() /
  /// set_overlay() covers more than half the window; otherwise only that
  /// rectangle is cleared and redrawn (scissor), with the same pixels a full
  /// redraw gives. Idle frames cost a blit. Throws GlError when the cache's
  /// framebuffer cannot be created.
  void draw_cached(const View& view, int width, int height, const DrawFlags& flags);
  const RedrawStats& last_redraw() const { return redraw_; }
  /// The cached picture as drawn (straight alpha, sRGB-encoded; rows from the
  /// top). Throws Error before the first draw_cached().
  Image read_cache() const;
  /// Draws into an offscreen multisampled framebuffer and reads it back as an
  /// Image (straight alpha, sRGB-encoded colours; rows from the top).
  /// Throws GlError when the framebuffer cannot be created.
  Image render_image(const View& view, int width, int height, const DrawFlags& flags, int samples = 8);

  /// Bytes held on the CPU side for local updates (mirror, tables, grid).
  size_t cpu_bytes() const;

 private:
  void draw_layers(const View& view, int width, int height, const DrawFlags& flags, bool subset);
  void write_vertex(size_t i, Vec2 p, const std::array<double, 3>& c);
  FBox triangle_box(int t) const;
  FBox line_box(const Overlay& o, int i) const;
  FBox point_box(const Overlay& o, int i) const;
  void build_tables();
  void upload_overlay_layers(const Overlay& o, bool lines, bool triangles, bool points);
  void mark_triangle_layer(const Overlay& before, const Overlay& after);
  void rebuild_overlay_grids();
  void next_generation();

  unsigned surface_program_ = 0, flat_program_ = 0, point_program_ = 0;
  unsigned surface_vao_ = 0, surface_vbo_ = 0, surface_ibo_ = 0, sub_vao_ = 0, sub_ibo_ = 0;
  unsigned lines_vao_ = 0, lines_vbo_ = 0, tris_vao_ = 0, tris_vbo_ = 0, points_vao_ = 0, points_vbo_ = 0;
  long long surface_indices_ = 0, sub_indices_ = 0;
  std::vector<std::uint32_t> indices_;
  // CPU mirror of the vertex buffer: x, y (relative to origin_), 3 colour
  // channels; the first base_vertices_ are the surface's, then n-gon centroids.
  std::vector<float> vdata_;
  size_t base_vertices_ = 0;
  std::vector<int> extra_face_;  ///< face of each centroid vertex
  std::vector<int> face_offsets_, face_vertices_;
  std::vector<int> vt_offsets_, vt_tris_;  ///< vertex -> triangles (CSR, ascending)
  // Tile grids over the mesh bounds at the last full upload: surface
  // triangles, overlay lines and points (for partial redraws).
  static constexpr int kTiles = 64;
  TileGrid triangle_grid_, line_grid_, point_grid_;
  std::vector<std::uint32_t> stamp_, vstamp_;
  std::uint32_t generation_ = 0;
  unsigned lines_sub_vao_ = 0, lines_sub_ibo_ = 0, points_sub_vao_ = 0, points_sub_ibo_ = 0;
  long long sub_line_indices_ = 0, sub_point_indices_ = 0;
  float max_point_size_ = 0;
  // Regions to redraw (mesh coordinates relative to origin_).
  FBox surface_dirty_, overlay_dirty_;
  float overlay_pad_px_ = 0;
  bool dirty_invalid_ = false;  ///< a non-finite coordinate: redraw all
  long long uploaded_since_draw_ = 0;
  Overlay overlay_;
  bool overlay_uploaded_ = false;
  Vec2 overlay_origin_{};
  unsigned cache_fbo_ = 0, cache_rb_ = 0;
  int cache_w_ = 0, cache_h_ = 0;
  bool cache_valid_ = false;
  View cache_view_{};
  DrawFlags cache_flags_{};
  RedrawStats redraw_;
  int line_vertices_ = 0, tri_vertices_ = 0, point_count_ = 0;
  ColorSpace space_ = ColorSpace::Lab;
  Vec2 origin_{};  ///< subtracted from positions before the float conversion
};

/// The triangles the rasteriser splits a surface into (core/face_triangles.h), as indices into its
/// positions extended by one centroid per n-gon (n >= 5), whose positions
/// and colours are appended to *extra_positions / *extra_colors (and its
/// face to *extra_faces when given).
std::vector<std::uint32_t> triangulate_like_rasterizer(const SurfaceData& surface, std::vector<Vec2>* extra_positions,
                                                       std::vector<std::array<double, 3>>* extra_colors,
                                                       std::vector<int>* extra_faces = nullptr);
inline std::vector<std::uint32_t> triangulate_like_rasterizer(const RefinedMesh& mesh,
                                                              std::vector<Vec2>* extra_positions,
                                                              std::vector<std::array<double, 3>>* extra_colors) {
  return triangulate_like_rasterizer(SurfaceData::of(mesh), extra_positions, extra_colors);
}

}  // namespace surf2d::viewer
