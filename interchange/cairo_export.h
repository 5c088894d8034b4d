#pragma once
// The same VectorSurface through Cairo's mesh pattern (cairo_pattern_create_mesh
// on Cairo's PDF and PS surfaces; Debian's Cairo 1.16 writes ShadingType 7
// for PDF and shfill for PostScript): the reference writer our own
// (vector_export.h) is measured against in bench/interchange and in the
// client tests. Every patch is written whole (flag 0), clipped by the
// outline; Cairo chooses its own coordinate encoding and compression.
#include <string>

#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"

namespace surf2d {

/// Png: Cairo's own rasteriser on an image surface of the page's CSS px size
/// (how Inkscape renders mesh gradients), the baseline for the SVG client test.
enum class CairoFormat { Pdf, Ps, Eps, Png };

/// The file Cairo writes for `surface` on `page`. Throws IoError when Cairo
/// reports an error.
std::string format_with_cairo(const VectorSurface& surface, const VectorPage& page, CairoFormat format);

}  // namespace surf2d
