// surf2d shade DRAWING.{json,svg} -o OUT.png: shading curves (dissertation
// chapter 5; docs/shading.md).
// surf2d-modules: shading photo strokes
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "apps/command.h"
#include "apps/common.h"
#include "apps/validators.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "core/json_read.h"
#include "gradmesh/png.h"
#include "offset/svg.h"
#include "shading/compose.h"
#include "shading/image_io.h"
#include "shading/scene.h"
#include "shading/svg_import.h"
#include "photo/io.h"
#include "strokes/shade_photo.h"

namespace surf2d::app {
namespace {

struct Args {
  std::string input, output, depth, flat, meshes, svg;
  std::optional<int> width, height;
  std::string view;
  int levels = 2;
  int solution = 2;
  bool raster = false, no_fix_folds = false, sixteen_bit = false, verbose = false;
  int threads = 0;
  double tolerance = 0;
  std::string over;  ///< a photograph under the shading (chapter 8)
  bool no_side_correction = false;  ///< --over: the heights as rendered
};

std::string lower_ext(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// Longest default image side when the view's own size is out of range.
constexpr int kDefaultSide = 1024;
/// An SVG larger than this (in px) is not rendered at its own size by default...
constexpr double kMaxDefaultPixels = 64.0 * 1024 * 1024;
/// ... but with this longest side.
constexpr double kDefaultSvgSide = 4096;

shading::SceneOptions scene_options(const Args& a) {
  shading::SceneOptions so;
  so.levels = a.levels;
  so.solution = a.solution;
  so.raster_meshing = a.raster;
  so.fix_folds = !a.no_fix_folds;
  so.threads = a.threads;
  so.medial_axis = !a.svg.empty();  // (the debug SVG draws it)
  return so;
}

CommandRegistration reg{{
    "shade",
    "Render a shading-curve drawing (JSON or SVG with data-surf2d curves) to a PNG image",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<Args>();
      sub.add_option("drawing", a->input,
                     "drawing: *.json (docs/drawing.md) or *.svg (data-surf2d attributes); '-': standard input")
          ->required();
      sub.add_option("-o,--output", a->output, "output image (*.png; '-': standard output)")->required();
      sub.add_option("--width,-W", a->width, "image width in pixels (default: from the height and the view's aspect)")
          ->check(integer_range(1, kMaxImageSide));
      sub.add_option("--height,-H", a->height, "image height in pixels (default: from the width and the view's aspect)")
          ->check(integer_range(1, kMaxImageSide));
      sub.add_option("--view", a->view,
                     "drawing rectangle shown, x0,y0,x1,y1 (y down); default: the domain (SVG: the page), else the "
                     "curves' box with their extents");
      sub.add_option("--levels", a->levels, "Catmull-Clark steps of the surfaces (the chapter uses 2)")
          ->check(integer_range(0, 6));
      sub.add_option("--solution", a->solution, "control meshes: 2 (particles, the default for shading, §4.2.6) or 1")
          ->check(integer_range(1, 2));
      sub.add_flag("--raster", a->raster, "mesh on the discrete distance transform (faster, approximate)");
      sub.add_flag("--no-fix-folds", a->no_fix_folds, "keep the extents where Solution 2's meshes fold (warned)");
      sub.add_option("--depth", a->depth, "also write the height image S: *.exr (float, every layer) or *.png (16-bit, "
                                          "bottom layer, S in [-100, 100] -> [0, 1])");
      sub.add_option("--flat", a->flat, "also write the flat image I (regions without shading, *.png)");
      sub.add_option("--meshes", a->meshes, "also write the control meshes (*.obj, *.ply or *.json)");
      sub.add_option("--svg", a->svg, "also write a debug SVG of the curves, rays and meshes (first layer with curves)");
      sub.add_option("--tolerance", a->tolerance,
                     "SVG input: largest distance between a path and its imported curve (default 1e-4 of the page "
                     "diagonal)")
          ->check(positive_number("a distance"));
      add_threads_option(sub, a->threads);
      sub.add_flag("--16bit", a->sixteen_bit, "write 16 bits per channel");
      sub.add_flag("-v,--verbose", a->verbose, "print sizes and timings");
      sub.add_option("--over", a->over,
                     "a photograph (.png, .jpg, .tif) the drawing's luminance shading is added to (section 8.1.2; the "
                     "drawing in its pixels; -o may then be .jpg or .tif too)");
      sub.add_flag("--no-side-correction", a->no_side_correction,
                   "--over: apply the heights as rendered, without chapter 7's wrong-side zeroing and fill at the "
                   "curves (docs/strokes.md)");
      return [a] {
        if (a->no_side_correction && a->over.empty()) throw ArgumentError("--no-side-correction needs --over");
        if (a->over.empty() && lower_ext(a->output) != ".png" && !is_stdio(a->output))
          throw ArgumentError("-o: the output must be a *.png file (or '-': a PNG on standard output), not '" +
                              a->output + "'");
        if (!a->over.empty() && !photo::format_from_extension(a->output))
          throw ArgumentError("-o " + a->output + ": unknown image extension; use .png, .jpg or .tif");
        if (!a->depth.empty() && lower_ext(a->depth) != ".png" && lower_ext(a->depth) != ".exr")
          throw ArgumentError("--depth " + a->depth + ": use *.exr or *.png");
        if (!a->flat.empty() && lower_ext(a->flat) != ".png") throw ArgumentError("--flat " + a->flat + ": use *.png");
        if (!a->meshes.empty() && lower_ext(a->meshes) != ".obj" && lower_ext(a->meshes) != ".ply" &&
            lower_ext(a->meshes) != ".json")
          throw ArgumentError("--meshes " + a->meshes + ": use *.obj, *.ply or *.json");
        if (!a->svg.empty() && lower_ext(a->svg) != ".svg") throw ArgumentError("--svg " + a->svg + ": use *.svg");
        // Outputs: writable, distinct, never the drawing.
        std::vector<std::pair<std::string, std::string>> outs = {{"-o", a->output}};
        for (auto [opt, path] : {std::pair{"--depth", a->depth}, std::pair{"--flat", a->flat},
                                 std::pair{"--meshes", a->meshes}, std::pair{"--svg", a->svg}})
          if (!path.empty()) outs.push_back({opt, path});
        for (size_t i = 0; i < outs.size(); ++i) {
          check_output_path(outs[i].second, outs[i].first);
          if (same_file(outs[i].second, a->input))
            throw ArgumentError(outs[i].first + " " + outs[i].second + ": would overwrite the drawing " + a->input);
          for (size_t k = 0; k < i; ++k)
            if (same_file(outs[i].second, outs[k].second))
              throw ArgumentError(outs[i].first + " " + outs[i].second + ": the same file as " + outs[k].first);
        }
        // Read (the checks and memory guard of every command: apps/common.h).
        const std::string text = read_input_file(a->input, "a drawing (*.json or *.svg)");
        const std::string name = input_name(a->input);  // ("-": <stdin>, an SVG told by its content)
        const bool is_svg = is_stdio(a->input) ? text_looks_like_xml(text) : lower_ext(a->input) == ".svg";
        {
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the file's text", static_cast<double>(text.size()));
          // pugixml's DOM and the shapes' paths; the JSON DOM (core/json_read.h).
          e.add(is_svg ? "its XML parse" : "its JSON parse",
                is_svg ? 16.0 * static_cast<double>(text.size()) : json_dom_bytes(text));
          guard_memory(e, "reading " + name);
        }
        shading::ShadingDrawing drawing;
        std::optional<ImageSize> svg_size;
        if (is_svg) {
          Warnings w;
          shading::SvgImportOptions so;
          so.tolerance = a->tolerance;
          const svg::Document doc = svg::parse_svg(text, name);
          w = doc.warnings;
          drawing = shading::from_svg(doc, so, w);
          warn_all(w);
          // The SVG's own size in px, unless it is too large to render 1:1.
          const double sw = doc.width, sh = doc.height;
          if (sw * sh > kMaxDefaultPixels || std::max(sw, sh) > kMaxImageSide) {
            const double f = std::min(kDefaultSvgSide / std::max(sw, sh), 1.0);
            svg_size = ImageSize{std::max(1, static_cast<int>(std::lround(sw * f))),
                                 std::max(1, static_cast<int>(std::lround(sh * f)))};
            warn(name + ": the SVG is " + std::to_string(std::lround(sw)) + " x " + std::to_string(std::lround(sh)) +
                 " px, too large to render at its own size; rendering " + std::to_string(svg_size->width) + " x " +
                 std::to_string(svg_size->height) + " px (use --width or --height)");
          } else {
            svg_size = ImageSize{std::max(1, static_cast<int>(std::lround(sw))), std::max(1, static_cast<int>(std::lround(sh)))};
          }
        } else {
          if (a->tolerance > 0) warn("--tolerance applies to SVG input only; ignored");
          drawing = shading::parse_drawing(text, name);  // validated
        }
        if (!a->over.empty()) {
          // over a photograph: its size and pixels are the view
          if (!a->view.empty() || a->width || a->height)
            throw ArgumentError("--over: the photo sets the view and size; drop --view / --width / --height");
          photo::Photo p = photo::read_photo(a->over);
          photo::apply_orientation(p);
          check_output_path(a->output, "-o");
          if (same_file(a->output, a->over)) throw ArgumentError("-o " + a->output + ": would overwrite the photo");
          const strokes::ShadeOverResult r = strokes::shade_over(p, std::move(drawing), scene_options(*a), !a->no_side_correction);
          warn_all(r.warnings, name);
          if (r.limited > 0)
            warn(a->over + ": " + std::to_string(r.limited) +
                 " pixel(s) reached the top (or bottom) of their range; their shading was limited there");
          if (a->verbose)
            std::cerr << "surf2d shade: " << a->output << ": over " << a->over << ", sides: " << r.sides.wrong_side
                      << " wrong-side pixel(s) zeroed, " << r.sides.filled << " unpainted pixel(s) filled\n";
          photo::write_photo(r.image, a->output);
          return 0;
        }
        // View and size.
        View view;
        if (!a->view.empty()) {
          const std::vector<double> v = parse_numbers(a->view, 4, "--view", "four numbers x0,y0,x1,y1");
          view = {v[0], v[1], v[2], v[3]};
          validate_view(view);
        } else {
          const Box2 b = shading::default_view_box(drawing);
          view = {b.x0, b.y0, b.x1, b.y1};
        }
        std::optional<int> width = a->width, height = a->height;
        if (!width && !height) {
          if (svg_size && a->view.empty()) {
            width = svg_size->width;
            height = svg_size->height;
          } else {
            const double w = view.x1 - view.x0, h = view.y1 - view.y0;
            if (std::max(w, h) >= 64 && std::max(w, h) <= 4096) width = static_cast<int>(std::lround(w));
            else if (w >= h) width = kDefaultSide;
            else height = kDefaultSide;
          }
        }
        const ImageSize size = resolve_size(view, width, height);
        {
          // Alive together while rendering: the construction (per sampled
          // curve segment the distance structures, columns, meshes and the
          // refined surfaces; measured on examples/shading), per pixel the
          // picture and per layer the flat image, the two height sums, the
          // colour sums and the composition's memo, and the PNG encoder.
          double segments = 0;
          for (const shading::Layer& l : drawing.layers) {
            for (const auto& dc : l.curves.curves) segments += 8.0 * static_cast<double>(dc.curve.points.size());
            for (const auto& line : l.curves.barriers) segments += static_cast<double>(line.size());
          }
          const double px = static_cast<double>(size.width) * size.height;
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the meshes and surfaces", 24576.0 * segments);
          e.add("the layers' images (" + std::to_string(drawing.layers.size()) + " layer(s))",
                px * 40.0 * static_cast<double>(drawing.layers.size()));
          e.add("the picture and its PNG", image_bytes(size.width, size.height, a->sixteen_bit ? 16 : 8));
          Blame blame;
          blame.usage = a->width || a->height;
          blame.prefix = (blame.usage ? "--width/--height: " : name + ": ") + std::to_string(size.width) + " x " +
                         std::to_string(size.height) + " px";
          guard_memory(e, "rendering", blame);
        }
        shading::Scene scene(std::move(drawing), scene_options(*a));
        scene.set_view(view, size.width, size.height);
        const Image* image = &scene.render();
        warn_all(scene.warnings(), name);
        if (is_stdio(a->output)) {  // a pipeline: the PNG on standard output
          const std::vector<unsigned char> png = encode_png(*image, a->sixteen_bit ? 16 : 8);
          write_stdout(std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
        } else {
          write_png(*image, a->output, a->sixteen_bit ? 16 : 8);
        }
        const shading::ShadingDrawing& d = scene.drawing();
        if (!a->depth.empty()) {
          std::vector<shading::FloatChannel> ch;
          std::vector<std::string> names;
          for (int l = 0; l < scene.num_layers(); ++l) {
            const std::string prefix = scene.num_layers() > 1 ? "layer" + std::to_string(l) + "." : "";
            names.push_back(prefix + "S");
            names.push_back(prefix + "S_rgb");
          }
          for (int l = 0; l < scene.num_layers(); ++l) {
            ch.push_back({names[2 * l], scene.depth(l).data()});
            ch.push_back({names[2 * l + 1], scene.rgb_depth(l).data()});
          }
          if (lower_ext(a->depth) == ".png" && scene.num_layers() > 1)
            warn("--depth " + a->depth + ": a PNG holds the bottom layer's luminance S only; use *.exr for every layer");
          shading::write_float_image(a->depth, size.width, size.height, ch, -100, 100);
        }
        if (!a->flat.empty()) write_png(scene.flat_picture(), a->flat, a->sixteen_bit ? 16 : 8);
        if (!a->meshes.empty()) {
          std::vector<offset::ControlMesh> all;
          for (int l = 0; l < scene.num_layers(); ++l)
            for (offset::ControlMesh cm : scene.meshes(l)) {
              if (scene.num_layers() > 1) cm.name = "layer" + std::to_string(l) + "_" + cm.name;
              all.push_back(std::move(cm));
            }
          offset::write_control_meshes(all, a->meshes);
        }
        if (!a->svg.empty()) {
          int l = 0;
          while (l + 1 < scene.num_layers() && scene.meshes(l).empty()) ++l;
          if (scene.num_layers() > 1) warn("--svg shows " + d.layers[l].label(l) + " only");
          offset::write_debug_svg(d.layers[l].meshed(), scene.offset_result(l), a->svg);
        }
        const shading::FrameStats& st = scene.stats();
        if (a->verbose) {
          std::cerr << "surf2d shade: " << a->output << ": " << size.width << "x" << size.height << ", view "
                    << view.x0 << "," << view.y0 << "," << view.x1 << "," << view.y1 << ", " << st.surfaces_total
                    << " surfaces, " << a->levels << " levels; meshing " << st.mesh_ms << " ms, flat " << st.flat_ms
                    << " ms, surfaces " << st.surface_ms << " ms, sums " << st.raster_ms << " ms, composition "
                    << st.composite_ms << " ms, total " << st.total_ms << " ms";
          if (st.heights_reduced > 0)
            std::cerr << "; clipping avoidance lowered " << st.heights_reduced << " column height(s)";
          std::cerr << "\n";
        }
        return 0;
      };
    },
    "use a smaller --width/--height, fewer --levels, or fewer layers"}};

}  // namespace
}  // namespace surf2d::app
