#pragma once
// Reading any mesh file surf2d knows, and pictures made of several meshes.
//
// read_any_mesh(): the native JSON, OBJ, PLY and OFF (halfedge/io.h), with
// the research tools' dialects recognised by their content (the Lieng et al.
// 2017 OFF dialect, lieng_off.h; the FASH OBJ dialect, fash_obj.h).
//
// A layered picture is a list of meshes drawn in order, each optionally
// clipped by a path: the meshes of an SVG file's mesh gradients (clipped by
// the shapes they fill, on the SVG's page), or several mesh files given
// together (the Lieng tool keeps the layers of a picture in separate files).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "edits/mesh_file.h"
#include "gradmesh/image.h"
#include "gradmesh/render.h"
#include "gradmesh/view.h"
#include "core/errors.h"
#include "svg/path.h"

namespace surf2d {

enum class MeshDialect { Native, LiengOff, FashObj };

/// Reads a mesh file, recognising the dialects; *dialect (optional) says
/// which. Warnings (naming the file) are appended to *warnings.
MeshWithEdits read_any_mesh(const std::filesystem::path& path, Warnings* warnings = nullptr,
                            MeshDialect* dialect = nullptr);

/// read_any_mesh() from the file's contents (`format` from its name);
/// `name` is used in messages.
MeshWithEdits parse_any_mesh(std::string_view text, FileFormat format, const std::string& name,
                             Warnings* warnings = nullptr, MeshDialect* dialect = nullptr);

/// True for *.svg (case-insensitive).
bool is_svg_path(const std::filesystem::path& path);

struct Layer {
  std::string name;            ///< "FILE", or "FILE#gradient-id" for an SVG mesh gradient
  MeshWithEdits file;
  std::optional<svg::Path> clip;  ///< the shape an SVG mesh gradient fills, in mesh units
};

struct LayeredPicture {
  std::vector<Layer> layers;     ///< in paint order
  std::optional<View> page;      ///< the SVG page (viewBox), when read from SVG
  std::optional<double> width_px, height_px;  ///< the SVG page's size in CSS px
};

struct SvgMeshImport;
/// Appends one layer per mesh gradient of `import` (read from `name`), each
/// clipped by its shape; the first SVG's page becomes the picture's page.
void add_svg_layers(LayeredPicture& picture, SvgMeshImport&& import, const std::string& name);

/// Reads each input in order: an SVG gives one layer per mesh gradient it
/// draws, any other file one layer. Throws as the readers do.
LayeredPicture read_layers(const std::vector<std::filesystem::path>& inputs, Warnings* warnings = nullptr);

/// The default view: the SVG page, else the control points' bounding box of
/// every layer plus 5 %.
View default_view(const LayeredPicture& picture);

/// Renders the layers on one canvas (`options` gives view, size, levels,
/// scheme...; levels default per layer as render() chooses them), each
/// clipped by its path (anti-aliased coverage), composited in order with
/// straight-alpha "over". Multi-resolution edits are applied. Folds are
/// reported in *warnings.
Image render_layers(const LayeredPicture& picture, const RenderOptions& options, Warnings* warnings = nullptr);

/// Anti-aliased coverage of a closed path (non-zero rule) on the pixel grid
/// of `view`, width x height: one alpha per pixel, row 0 at view.y0.
std::vector<float> path_coverage(const svg::Path& path, const View& view, int width, int height);

}  // namespace surf2d
