#pragma once
// OpenGL 3.3 core drawing for the viewer: the refined surface with the CPU
// rasteriser's colour pipeline (gradmesh/rasterize.h: the same triangulation
// of faces, working-space colours interpolated linearly across each triangle
// and converted to sRGB per fragment with halfedge/colour.h's formulas,
// later faces drawn over earlier ones), plus overlays (lines, flat triangles,
// round points). Needs a current OpenGL 3.3 core context (GLEW initialised).
#include <array>
#include <cstdint>
#include <vector>

#include "gradmesh/image.h"
#include "gradmesh/view.h"
#include "halfedge/colour.h"
#include "halfedge/types.h"
#include "subdivide/refine.h"

namespace surf2d::viewer {

using Rgba = std::array<float, 4>;

/// Overlay geometry, rebuilt by the viewer when its content changes.
struct Overlay {
  std::vector<Vec2> line_points;          ///< pairs: GL_LINES
  std::vector<Rgba> line_colors;          ///< one per line point
  std::vector<Vec2> triangle_points;      ///< triples: filled, blended
  std::vector<Rgba> triangle_colors;
  std::vector<Vec2> points;               ///< round markers
  std::vector<Rgba> point_colors;
  std::vector<float> point_sizes;         ///< diameter in pixels
  void clear() { *this = Overlay{}; }
};

struct DrawFlags {
  bool surface = true;
  bool overlay = true;
  Rgba background{0, 0, 0, 0};
};

class Renderer {
 public:
  /// Compiles the shaders. Throws Error with the GL info log on failure.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads the refined surface (triangulated as the rasteriser does).
  /// With same_topology (faces unchanged since the last call) only the vertex
  /// buffer is rebuilt.
  void set_surface(const RefinedMesh& mesh, bool same_topology = false);
  void set_overlay(const Overlay& overlay);
  /// Number of surface triangles uploaded.
  long long surface_triangles() const { return surface_indices_; }

  /// Draws into the currently bound framebuffer (viewport width x height).
  void draw(const View& view, int width, int height, const DrawFlags& flags);
  /// draw() into a cached texture only when something changed (content
  /// uploaded since the last call, view, size or flags), then copies it to
  /// the default framebuffer: idle frames cost a blit.
  void draw_cached(const View& view, int width, int height, const DrawFlags& flags);
  /// Draws into an offscreen multisampled framebuffer and reads it back as an
  /// Image (straight alpha, sRGB-encoded colours; rows from the top).
  /// Throws Error when the framebuffer cannot be created.
  Image render_image(const View& view, int width, int height, const DrawFlags& flags, int samples = 8);

 private:
  unsigned surface_program_ = 0, flat_program_ = 0, point_program_ = 0;
  unsigned surface_vao_ = 0, surface_vbo_ = 0, surface_ibo_ = 0;
  unsigned lines_vao_ = 0, lines_vbo_ = 0, tris_vao_ = 0, tris_vbo_ = 0, points_vao_ = 0, points_vbo_ = 0;
  long long surface_indices_ = 0;
  std::vector<std::uint32_t> indices_;
  std::vector<Vec2> extra_positions_;
  unsigned cache_fbo_ = 0, cache_rb_ = 0;
  int cache_w_ = 0, cache_h_ = 0;
  bool cache_valid_ = false;
  View cache_view_{};
  DrawFlags cache_flags_{};
  int line_vertices_ = 0, tri_vertices_ = 0, point_count_ = 0;
  ColorSpace space_ = ColorSpace::Lab;
  Vec2 origin_{};  ///< subtracted from positions before the float conversion
};

/// The triangles the rasteriser splits `mesh` into, as indices into
/// mesh.positions extended by one centroid per n-gon (n >= 5), whose
/// positions and colours are appended to *extra_positions / *extra_colors.
std::vector<std::uint32_t> triangulate_like_rasterizer(const RefinedMesh& mesh, std::vector<Vec2>* extra_positions,
                                                       std::vector<std::array<double, 3>>* extra_colors);

}  // namespace surf2d::viewer
