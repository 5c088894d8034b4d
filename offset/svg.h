#pragma once
// Debug SVG of a meshing run (like Figs 4.13 and 4.15): curves, control
// polygons, normals, medial axis, rays (tagged rays in blue) and meshes.
#include <filesystem>
#include <string>

#include "offset/drawing.h"
#include "offset/offset.h"

namespace surf2d::offset {

/// The SVG document (y axis pointing down as in images).
std::string debug_svg(const Drawing& drawing, const OffsetResult& result);
/// Writes debug_svg() atomically. Throws IoError.
void write_debug_svg(const Drawing& drawing, const OffsetResult& result, const std::filesystem::path& path);

}  // namespace surf2d::offset
