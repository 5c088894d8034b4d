#include "interchange/layers.h"

#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "edits/evaluator.h"
#include "halfedge/detail/text_scan.h"
#include "interchange/fash_obj.h"
#include "interchange/lieng_off.h"
#include "interchange/svg_import.h"

namespace surf2d {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string slurp(const std::filesystem::path& p) { return detail::read_file_bytes(p); }

}  // namespace

bool is_svg_path(const std::filesystem::path& path) { return lower_extension(path) == ".svg"; }

MeshWithEdits parse_any_mesh(std::string_view text, FileFormat format, const std::string& name, Warnings* warnings,
                             MeshDialect* dialect) {
  if (dialect) *dialect = MeshDialect::Native;
  if (format == FileFormat::Off && is_lieng_off(text)) {
    if (dialect) *dialect = MeshDialect::LiengOff;
    return parse_lieng_off(text, name, warnings);
  }
  if (format == FileFormat::Obj && is_fash_obj(text)) {
    if (dialect) *dialect = MeshDialect::FashObj;
    return parse_fash_obj(text, name, warnings);
  }
  return parse_mesh_with_edits(text, format, name, warnings);
}

MeshWithEdits read_any_mesh(const std::filesystem::path& path, Warnings* warnings, MeshDialect* dialect) {
  const FileFormat format = format_from_path(path);
  return parse_any_mesh(slurp(path), format, path.string(), warnings, dialect);
}

void add_svg_layers(LayeredPicture& pic, SvgMeshImport&& imp, const std::string& name) {
  if (!pic.page) {
    pic.page = View{imp.page.x0, imp.page.y0, imp.page.x1, imp.page.y1};
    pic.width_px = imp.width;
    pic.height_px = imp.height;
  }
  for (auto& m : imp.meshes) {
    Layer l;
    l.name = name + "#" + m.gradient;
    l.file.mesh = std::move(m.mesh);
    l.file.edits = std::move(m.edits);
    l.clip = std::move(m.clip);
    pic.layers.push_back(std::move(l));
  }
}

LayeredPicture read_layers(const std::vector<std::filesystem::path>& inputs, Warnings* warnings) {
  LayeredPicture pic;
  for (const auto& in : inputs) {
    if (is_svg_path(in)) {
      SvgMeshImport imp = read_svg_meshes(in);
      if (warnings) warnings->insert(warnings->end(), imp.warnings.begin(), imp.warnings.end());
      add_svg_layers(pic, std::move(imp), in.string());
    } else {
      Layer l;
      l.name = in.string();
      l.file = read_any_mesh(in, warnings);
      pic.layers.push_back(std::move(l));
    }
  }
  if (pic.layers.empty()) throw ArgumentError("read_layers: no input");
  return pic;
}

View default_view(const LayeredPicture& pic) {
  if (pic.page) return *pic.page;
  Box2 box;
  for (const Layer& l : pic.layers)
    for (const Vec2& p : l.file.mesh.positions) box.add(p);
  return view_of_box(box);
}

std::vector<float> path_coverage(const svg::Path& path, const View& view, int width, int height) {
  validate_size(width, height);
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_A8, width, height);
  cairo_t* cr = cairo_create(s);
  cairo_scale(cr, width / (view.x1 - view.x0), height / (view.y1 - view.y0));
  cairo_translate(cr, -view.x0, -view.y0);
  for (const auto& sub : path.subpaths) {
    cairo_move_to(cr, sub.start.x, sub.start.y);
    for (const auto& seg : sub.segments) cairo_curve_to(cr, seg.p1.x, seg.p1.y, seg.p2.x, seg.p2.y, seg.p3.x, seg.p3.y);
    cairo_close_path(cr);
  }
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_fill(cr);
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  std::vector<float> out(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) out[static_cast<size_t>(y) * width + x] = data[y * stride + x] / 255.0f;
  cairo_destroy(cr);
  cairo_surface_destroy(s);
  return out;
}

Image render_layers(const LayeredPicture& pic, const RenderOptions& options, Warnings* warnings) {
  RenderOptions o = options;
  if (!o.view) o.view = default_view(pic);
  if (!o.width && !o.height) {
    if (pic.width_px && pic.page) o.width = std::max(1, static_cast<int>(std::lround(*pic.width_px)));
    else o.width = 800;
  }
  Image canvas;
  for (const Layer& layer : pic.layers) {
    const Mesh& mesh = layer.file.mesh;
    RenderOptions lo = o;
    if (!o.space) lo.space = mesh.space;
    const RenderPlan plan = plan_render(mesh, layer.file.edits, lo);
    // One evaluation path: the mesh with its edits (gradmesh/render.h).
    Image img = render(mesh, layer.file.edits, lo, warnings);
    if (layer.clip) {
      const std::vector<float> cov = path_coverage(*layer.clip, plan.view, plan.width, plan.height);
      for (size_t i = 0; i < cov.size(); ++i) img.pixels[4 * i + 3] *= cov[i];
    }
    if (canvas.empty()) {
      canvas = std::move(img);
      continue;
    }
    for (size_t i = 0; i < canvas.pixels.size(); i += 4) {
      const float as = img.pixels[i + 3], ad = canvas.pixels[i + 3];
      const float a = as + ad * (1 - as);
      for (int c = 0; c < 3; ++c)
        canvas.pixels[i + c] = a > 0 ? (img.pixels[i + c] * as + canvas.pixels[i + c] * ad * (1 - as)) / a : 0.f;
      canvas.pixels[i + 3] = a;
    }
  }
  return canvas;
}

}  // namespace surf2d
