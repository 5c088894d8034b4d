// surf2d render IN -o OUT.png: refine the gradient mesh and rasterise it;
// -o OUT.pdf / .ps / .eps / .svg writes the same page as vector graphics.
// surf2d-modules: subdivide gradmesh edits offset interchange
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/validators.h"
#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "core/atomic_file.h"
#include "core/enum_names.h"
#include "apps/vector_output.h"
#include "apps/view_fit.h"
#include "interchange/layers.h"
#include "gradmesh/png.h"
#include "halfedge/corners.h"
#include "halfedge/validate.h"
#include "gradmesh/render.h"
#include "gradmesh/view.h"
#include "offset/control_mesh.h"

namespace surf2d::app {
namespace {

/// Width used when neither --width nor --height is given.
constexpr int kCliDefaultWidth = 800;

struct Args {
  std::string input, output;
  std::vector<std::string> inputs;  ///< several: layers composited in order
  RefineArgs refine;
  bool levels_given = false;
  std::optional<int> width, height;
  std::string view;
  bool sixteen_bit = false;
  int compression = kDefaultPngCompression;
  bool uniform = false;
  bool verbose = false;
  VectorArgs vector;
};

/// "x0,y0,x1,y1" -> View; ArgumentError (usage) when malformed.
View parse_view(const std::string& text) {
  const std::vector<double> v = parse_numbers(text, 4, "--view", "four numbers x0,y0,x1,y1");
  View view{v[0], v[1], v[2], v[3]};
  validate_view(view);
  return view;
}

/// The input as a gradient mesh; `surf2d offset`'s control meshes (any of
/// its formats) become offset::height_mesh() (grey = height) and `heights`
/// is set, for color_by_height() after rendering.
MeshWithEdits load_render_input(const std::string& path, std::optional<offset::HeightMesh>& heights,
                                std::optional<SourcePage>* page) {
  try {
    return load_mesh_with_edits(path, page);
  } catch (const WrongKindError& e) {
    if (e.kind != FileKind::ControlMeshes) throw;
  }
  const std::vector<offset::ControlMesh> meshes =
      offset::parse_control_meshes(read_input_file(path, "a control-mesh file"), path);
  heights = offset::height_mesh(meshes);
  if (y_up_option())
    for (Vec2& p : heights->mesh.positions) p.y = -p.y;
  Warnings warnings;
  MeshWithEdits file{heights->mesh, {}};
  validate(file.mesh, path, &warnings);
  if (corners_option()) mark_boundary_corners(file.mesh, *corners_option());
  warn_all(warnings, path);
  std::cerr << "surf2d render: " << path << ": " << meshes.size() << " control mesh(es) of `surf2d offset`, "
            << "coloured by height from " << heights->lo << " (dark violet) to " << heights->hi << " (yellow)\n";
  return file;
}

/// PNG bytes to `output` ("-": standard output, in a pipeline), atomically.
void write_png_bytes(const std::vector<unsigned char>& png, const std::string& output) {
  const std::string_view bytes(reinterpret_cast<const char*>(png.data()), png.size());
  if (is_stdio(output)) write_stdout(bytes);
  else write_bytes_atomic(output, bytes);
}

/// The PNG of `image` to `output`.
void write_png_output(const Image& image, const std::string& output, bool sixteen_bit, int compression) {
  write_png_bytes(encode_png(image, sixteen_bit ? 16 : 8, compression), output);
}

/// Maps each pixel's grey (the linear value t of offset::height_mesh) to
/// offset::height_colour(t); coverage (alpha) is kept.
void color_by_height(Image& image) {
  for (int row = 0; row < image.height; ++row)
    for (int col = 0; col < image.width; ++col) {
      float* p = image.pixel(col, row);
      if (p[3] <= 0) continue;
      const Color3 c = offset::height_color(srgb_to_linear(p[0]));
      p[0] = c[0], p[1] = c[1], p[2] = c[2];
    }
}

CommandRegistration reg{{
    "render",
    "Render a gradient mesh to a PNG image, or to the same page as vector graphics (PDF, PS, EPS)",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<Args>();
      sub.add_option("input", args->inputs,
                     "control mesh (*.gmesh.json, *.obj, *.ply, *.off; the Lieng 2017 OFF and FASH OBJ dialects; "
                     "*.svg: its mesh gradients, each clipped by the shape it fills, on the SVG's page; '-': "
                     "standard input); several inputs are layers drawn in order on one PNG (the Lieng tool's "
                     "layer files)")
          ->required();
      sub.add_option("-o,--output", args->output,
                     "output image (*.png; '-': standard output, PNG), or the same page as vector graphics "
                     "(*.pdf, *.ps, *.eps, *.svg: tensor-product patches of the limit surface)")
          ->required();
      args->refine.levels = -1;  // automatic unless --levels is given
      add_refine_options(sub, args->refine, /*with_limit=*/false);
      sub.add_option("--width,-W", args->width, "image width in pixels (default: from --height and the view's aspect, else 800)")
          ->check(integer_range(1, kMaxImageSide));
      sub.add_option("--height,-H", args->height, "image height in pixels (default: from the width and the view's aspect)")
          ->check(integer_range(1, kMaxImageSide));
      sub.add_option("--view", args->view,
                     "mesh rectangle shown, x0,y0,x1,y1 (y down); default: control bounding box + 5% margin");
      sub.add_flag("--16bit", args->sixteen_bit, "write 16 bits per channel");
      sub.add_option("--compression", args->compression,
                     "PNG compression level, 0 (none, fastest) .. 12 (smallest file, slowest); default 1 "
                     "(fast; files ~20% larger than zlib's default)")
          ->check(integer_range(0, kMaxPngCompression));
      sub.add_flag("--uniform", args->uniform,
                   "without --levels: refine uniformly to the automatic level instead of tessellating the limit "
                   "surface adaptively for the output size (the default)");
      sub.add_flag("-v,--verbose", args->verbose, "print the chosen view, size and levels");
      add_vector_options(sub, args->vector, false);
      return [args] {
        args->input = args->inputs.front();
        const std::string ext = ascii_lower(std::filesystem::path(args->output).extension().string());
        const VectorFormat vformat = is_stdio(args->output) ? VectorFormat::None : vector_format_of(args->output);
        if (vformat == VectorFormat::None && ext != ".png" && !is_stdio(args->output))
          throw ArgumentError("-o: the output must be a *.png, *.pdf, *.ps, *.eps or *.svg file (or '-': a PNG on "
                              "standard output), not '" + args->output + "'");
        if (vformat != VectorFormat::None && args->inputs.size() > 1)
          throw ArgumentError("-o: several inputs are drawn as layers on one PNG; vector output (" + args->output +
                              ") takes one mesh");
        check_output_path(args->output, "-o");
        std::optional<View> view;
        if (!args->view.empty()) view = parse_view(args->view);
#ifdef SURF2D_HAVE_INTERCHANGE
        if (vformat == VectorFormat::None && (args->inputs.size() > 1 || is_svg_input(args->input))) {
          // Layers (several files, or an SVG's mesh gradients with their clips).
          const LayeredPicture picture = load_layers(args->inputs);
          RenderOptions options;
          Mesh probe = picture.layers.front().file.mesh;  // refine_options applies --space to it
          options.refine = refine_options(args->refine, probe);
          options.refine.levels = args->refine.levels >= 0 ? args->refine.levels : kAutoLevels;
          options.refine.limit = true;
          options.adaptive = !args->uniform;
          if (!args->refine.space.empty()) options.space = probe.space;  // else each layer's own
          options.view = view;
          options.width = args->width;
          options.height = args->height;
          fit_view_to_size(options, default_view(picture), args->input);
          Warnings warnings;
          Image image;
          try {
            image = render_layers(picture, options, &warnings);
          } catch (const InputError& e) {
            throw InputError(args->input + ": " + e.what());  // (e.g. the tessellation's memory refusal)
          }
          warn_all(warnings);
          if (args->verbose)
            std::cerr << "surf2d: " << args->output << ": " << picture.layers.size() << " layers, " << image.width
                      << "x" << image.height << "\n";
          write_png_output(image, args->output, args->sixteen_bit, args->compression);
          return 0;
        }
#endif
        if (vformat != VectorFormat::None) {
          if (args->sixteen_bit) throw ArgumentError("--16bit applies to PNG output only");
          if (args->refine.levels >= 0)
            warn("--levels does not apply to vector output (the patches are the limit surface); "
                 "--patch-level chooses the level they come from");
          std::optional<SourcePage> source_page;  // an SVG input: its page is the default
          MeshWithEdits file;
          try {
            file = load_mesh_with_edits(args->input, &source_page);
          } catch (const WrongKindError& e) {
            if (e.kind != FileKind::ControlMeshes) throw;
            throw InputError(input_name(args->input) + " is " + describe_file_kind(e.kind) +
                             "; it is drawn coloured by height on a PNG only (-o OUT.png)");
          }
          write_vector_page(file, args->refine, args->vector, source_page, view, args->width, args->height,
                            args->input, args->output, vformat);
          return 0;
        }
        std::optional<offset::HeightMesh> heights;
        std::optional<SourcePage> source_page;  // an SVG input: its page is the default view and size
        MeshWithEdits file = load_render_input(args->input, heights, &source_page);
        Mesh& mesh = file.mesh;
        RenderOptions options;
        options.refine = refine_options(args->refine, mesh);
        options.refine.levels = args->refine.levels >= 0 ? args->refine.levels : kAutoLevels;
        options.refine.limit = true;
        options.adaptive = !args->uniform;
        options.space = mesh.space;
        options.view = view;
        options.width = args->width;
        options.height = args->height;
        if (!options.width && !options.height)
          options.width = source_page ? std::max(1, static_cast<int>(std::lround(source_page->width_px))) : kCliDefaultWidth;
        if (source_page && !options.view) {
          const View page{source_page->x0, source_page->y0, source_page->x1, source_page->y1};
          fit_view_to_size(options, page, args->input);
          if (!options.view) options.view = page;
        } else {
          fit_view_to_size(options, mesh, args->input);
        }
        if (file.edits.max_level() > kMaxLevels)
          throw InputError(args->input + ": " + file.edits.deepest_text() + " lies deeper than level " +
                           std::to_string(kMaxLevels) + ", the deepest surf2d refines; remove it from \"edits\"");
        {
          const RenderPlan plan = plan_render(mesh, file.edits, options);
          if (args->refine.levels >= 0) {
            const int visible = visible_levels(mesh, options.refine.scheme, plan.view, plan.width, plan.height);
            if (args->refine.levels > visible)
              warn("--levels " + std::to_string(args->refine.levels) + ": at " + std::to_string(plan.width) + "x" +
                   std::to_string(plan.height) + " the refined edges are at most about 1 pixel long from level " +
                   std::to_string(visible) + " on; each level beyond costs about 4x the time and memory without a "
                   "visible change (without --levels the render is adaptive and follows the output size)");
          }
          RefineOptions r = options.refine;
          r.levels = plan.levels;
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the mesh", mesh_bytes(mesh));
          add_refinement(e, mesh, r);
          const int depth = args->sixteen_bit ? 16 : 8;
          e.add("the " + std::to_string(plan.width) + "x" + std::to_string(plan.height) + " image",
                heights ? image_bytes(plan.width, plan.height, depth) : png_bytes(plan.width, plan.height, depth));
          Blame blame;
          if (plan.edits_deeper) {
            blame.prefix = args->input + ": " + file.edits.deepest_text() + " needs " + std::to_string(r.levels) +
                           " refinement levels";
            blame.suffix = " (or remove the deepest edits from \"edits\")";
          }
          guard_memory(e, "rendering", blame);
          // Adaptive: once render() knows the tessellation's size, the same
          // estimate with it (before it is allocated).
          if (plan.adaptive)
            options.on_tessellation_size = [e, blame](long long vertices, long long faces) {
              MemoryEstimate with = e;
              with.add("the adaptive tessellation (" + std::to_string(vertices) + " vertices, " +
                           std::to_string(faces) + " faces)",
                       tessellation_bytes(vertices, faces));
              guard_memory(with, "rendering (adaptive)", blame);
            };
        }
        // Edits live at given levels: render() refines at least that deep and
        // applies them between the levels.
        // Without the height colouring the rasteriser writes the PNG's rows
        // directly (render_png: no float image, the same bytes).
        Warnings warnings;
        Image image;
        std::vector<unsigned char> png;
        try {
          if (heights) image = render(mesh, file.edits, options, &warnings);
          else png = render_png(mesh, file.edits, options, args->sixteen_bit ? 16 : 8, args->compression, &warnings);
        } catch (const InputError& e) {
          throw InputError(args->input + ": " + e.what());  // the library names the element, we the file
        }
        warn_all(warnings, args->input);
        if (args->verbose) {
          const RenderPlan plan = plan_render(mesh, file.edits, options);
          std::cerr << "surf2d: " << args->output << ": " << plan.width << "x" << plan.height << ", view "
                    << plan.view.x0 << "," << plan.view.y0 << "," << plan.view.x1 << "," << plan.view.y1
                    << ", " << (plan.adaptive ? "adaptive from level " : "") << plan.levels
                    << (plan.adaptive ? " (" : " levels (") << to_string(options.refine.scheme) << ", "
                    << to_string(plan.space) << ")\n";
        }
        if (heights) {
          color_by_height(image);
          write_png_output(image, args->output, args->sixteen_bit, args->compression);
        } else {
          write_png_bytes(png, args->output);
        }
        return 0;
      };
    },
    "use fewer --levels or a smaller --width/--height", /*progress=*/true}};

}  // namespace
}  // namespace surf2d::app
