#include "interchange/cairo_export.h"

#include <cairo-pdf.h>
#include <cairo-ps.h>
#include <cairo.h>

#include <cmath>

#include "core/errors.h"

namespace surf2d {
namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string format_with_cairo(const VectorSurface& s, const VectorPage& page, CairoFormat format) {
  std::string out;
  // PNG: the page in CSS px on Cairo's image surface (what Inkscape renders mesh gradients with).
  const int wpx = static_cast<int>(std::lround(page.width_pt / kPointsPerUnit)),
            hpx = static_cast<int>(std::lround(page.height_pt / kPointsPerUnit));
  cairo_surface_t* surf =
      format == CairoFormat::Pdf   ? cairo_pdf_surface_create_for_stream(append, &out, page.width_pt, page.height_pt)
      : format == CairoFormat::Png ? cairo_image_surface_create(CAIRO_FORMAT_ARGB32, wpx, hpx)
                                   : cairo_ps_surface_create_for_stream(append, &out, page.width_pt, page.height_pt);
  if (format == CairoFormat::Eps) cairo_ps_surface_set_eps(surf, 1);
  cairo_t* cr = cairo_create(surf);
  const View& v = page.view;
  if (format == CairoFormat::Png)
    cairo_scale(cr, wpx / (v.x1 - v.x0), hpx / (v.y1 - v.y0));
  else
    cairo_scale(cr, page.width_pt / (v.x1 - v.x0), page.height_pt / (v.y1 - v.y0));
  cairo_translate(cr, -v.x0, -v.y0);
  for (const auto& loop : s.outline) {
    cairo_move_to(cr, loop[0].x, loop[0].y);
    for (size_t k = 1; k + 2 < loop.size(); k += 3)
      cairo_curve_to(cr, loop[k].x, loop[k].y, loop[k + 1].x, loop[k + 1].y, loop[k + 2].x, loop[k + 2].y);
    cairo_close_path(cr);
  }
  if (!s.outline.empty()) cairo_clip(cr);
  cairo_pattern_t* mesh = cairo_pattern_create_mesh();
  for (const TensorPatches* set : {&s.underlay, &s.patches})  // (the underlay first, as our writer paints it)
  for (long long p = 0; p < set->size(); ++p) {
    const TensorPatches& P = *set;
    auto q = [&](int r, int c) { return P.point(p, r, c); };
    cairo_mesh_pattern_begin_patch(mesh);
    cairo_mesh_pattern_move_to(mesh, q(0, 0).x, q(0, 0).y);
    cairo_mesh_pattern_curve_to(mesh, q(0, 1).x, q(0, 1).y, q(0, 2).x, q(0, 2).y, q(0, 3).x, q(0, 3).y);
    cairo_mesh_pattern_curve_to(mesh, q(1, 3).x, q(1, 3).y, q(2, 3).x, q(2, 3).y, q(3, 3).x, q(3, 3).y);
    cairo_mesh_pattern_curve_to(mesh, q(3, 2).x, q(3, 2).y, q(3, 1).x, q(3, 1).y, q(3, 0).x, q(3, 0).y);
    cairo_mesh_pattern_curve_to(mesh, q(2, 0).x, q(2, 0).y, q(1, 0).x, q(1, 0).y, q(0, 0).x, q(0, 0).y);
    const int ir[4] = {1, 1, 2, 2}, ic[4] = {1, 2, 2, 1};
    for (int k = 0; k < 4; ++k) cairo_mesh_pattern_set_control_point(mesh, k, q(ir[k], ic[k]).x, q(ir[k], ic[k]).y);
    for (int k = 0; k < 4; ++k) {
      const float* c = P.rgb.data() + 12 * p + 3 * k;
      cairo_mesh_pattern_set_corner_color_rgb(mesh, k, c[0], c[1], c[2]);
    }
    cairo_mesh_pattern_end_patch(mesh);
  }
  cairo_set_source(cr, mesh);
  cairo_paint(cr);
  cairo_pattern_destroy(mesh);
  cairo_destroy(cr);
  if (format == CairoFormat::Png) cairo_surface_write_to_png_stream(surf, append, &out);
  cairo_surface_finish(surf);
  const cairo_status_t st = cairo_surface_status(surf);
  cairo_surface_destroy(surf);
  if (st != CAIRO_STATUS_SUCCESS) throw IoError(std::string("cairo: ") + cairo_status_to_string(st));
  return out;
}

}  // namespace surf2d
