#pragma once
// The view of a picture whose width and height are both given (surf2d render
// to PNG and to vector pages, surf2d convert to vector pages): letterboxed,
// never stretched unless a --view asks for it.
#include <cmath>
#include <sstream>
#include <string>

#include "apps/diagnostics.h"
#include "gradmesh/render.h"
#include "gradmesh/view.h"

namespace surf2d::app {

/// -W and -H both given: without --view the default view is widened (or
/// heightened) about its centre to the image's aspect, so the mesh is
/// letterboxed, never stretched; with a --view of another aspect the picture
/// is stretched as asked, with a warning saying by how much.
/// `picture_view` is the view shown without --view (the mesh's, a layered
/// picture's, an SVG's page).
inline void fit_view_to_size(RenderOptions& options, const View& picture_view, const std::string& input) {
  if (!options.width || !options.height) return;
  const double image_aspect = static_cast<double>(*options.width) / *options.height;
  if (!options.view) {
    View v = picture_view;
    const double w = v.x1 - v.x0, h = v.y1 - v.y0;
    if (!(w > 0 && h > 0)) return;
    if (w / h < image_aspect) {
      const double grow = (h * image_aspect - w) / 2;
      v.x0 -= grow, v.x1 += grow;
    } else {
      const double grow = (w / image_aspect - h) / 2;
      v.y0 -= grow, v.y1 += grow;
    }
    options.view = v;
    return;
  }
  const View& v = *options.view;
  const double view_aspect = (v.x1 - v.x0) / (v.y1 - v.y0);
  const double stretch = image_aspect / view_aspect;
  if (std::abs(stretch - 1) > 0.005) {
    std::ostringstream os;
    os.precision(3);
    os << "-W " << *options.width << " -H " << *options.height << " with a --view of aspect " << view_aspect
       << ": the picture is stretched " << (stretch > 1 ? stretch : 1 / stretch) << "x "
       << (stretch > 1 ? "horizontally" : "vertically") << "; give only -W or -H, or a view of aspect "
       << image_aspect;
    warn(input + ": " + os.str());
  }
}

inline void fit_view_to_size(RenderOptions& options, const Mesh& mesh, const std::string& input) {
  if (mesh.num_vertices() == 0) return;
  fit_view_to_size(options, default_view(mesh), input);
}

}  // namespace surf2d::app
