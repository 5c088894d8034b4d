// surf2d render IN -o OUT.png: refine the gradient mesh and rasterise it;
// -o OUT.pdf / .ps / .eps writes the same page as vector graphics.
// surf2d-modules: subdivide gradmesh edits interchange
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "apps/vector_output.h"
#include "interchange/layers.h"
#include "gradmesh/png.h"
#include "gradmesh/render.h"
#include "gradmesh/view.h"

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

CommandRegistration reg{{
    "render",
    "Render a gradient mesh to a PNG image, or to the same page as vector graphics (PDF, PS, EPS)",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<Args>();
      sub.add_option("input", args->inputs,
                     "control mesh (*.gmesh.json, *.obj, *.ply, *.off; the Lieng 2017 OFF and FASH OBJ dialects; "
                     "*.svg: its mesh gradients, each clipped by the shape it fills, on the SVG's page); several "
                     "inputs are layers drawn in order on one PNG (the Lieng tool's layer files)")
          ->required();
      sub.add_option("-o,--output", args->output,
                     "output image (*.png), or the same page as vector graphics (*.pdf, *.ps, *.eps, *.svg: "
                     "tensor-product patches of the limit surface)")
          ->required();
      args->refine.levels = -1;  // automatic unless --levels is given
      add_refine_options(sub, args->refine, /*with_limit=*/false);
      sub.add_option("--width,-W", args->width, "image width in pixels (default: from --height and the view's aspect, else 800)")
          ->check(CLI::Range(1, kMaxImageSide));
      sub.add_option("--height,-H", args->height, "image height in pixels (default: from the width and the view's aspect)")
          ->check(CLI::Range(1, kMaxImageSide));
      sub.add_option("--view", args->view,
                     "mesh rectangle shown, x0,y0,x1,y1 (y down); default: control bounding box + 5% margin");
      sub.add_option("--threads,-j", args->refine.threads, "worker threads (0: all cores, 1: serial)")
          ->check(CLI::Range(0, 1024));
      sub.add_flag("--16bit", args->sixteen_bit, "write 16 bits per channel");
      sub.add_option("--compression", args->compression,
                     "PNG compression level, 0 (none, fastest) .. 12 (smallest file, slowest); default 1 "
                     "(fast; files ~20% larger than zlib's default)")
          ->check(CLI::Range(0, kMaxPngCompression));
      sub.add_flag("--uniform", args->uniform,
                   "without --levels: refine uniformly to the automatic level instead of tessellating the limit "
                   "surface adaptively for the output size (the default)");
      sub.add_flag("-v,--verbose", args->verbose, "print the chosen view, size and levels");
      add_vector_options(sub, args->vector, false);
      return [args] {
        args->input = args->inputs.front();
#ifdef SURF2D_HAVE_INTERCHANGE
        if (args->inputs.size() > 1 || is_svg_path(args->input)) {
          // Layers (several files, or an SVG's mesh gradients with their clips).
          std::string lext = std::filesystem::path(args->output).extension().string();
          for (char& ch : lext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
          if (lext != ".png" && args->inputs.size() > 1)
            throw ArgumentError("-o: several inputs are drawn as layers on one PNG; vector output (" + args->output +
                                ") takes one mesh");
          if (lext == ".png") {
            check_output_path(args->output, "-o");
            std::vector<std::filesystem::path> paths;
            for (const std::string& in : args->inputs) {
              (void)read_input_file(in, "a mesh or SVG file");  // existence, size and memory checks
              paths.emplace_back(in);
            }
            Warnings warnings;
            const LayeredPicture picture = read_layers(paths, &warnings);
            RenderOptions options;
            Mesh probe = picture.layers.front().file.mesh;  // refine_options applies --space to it
            options.refine = refine_options(args->refine, probe);
            options.refine.levels = args->refine.levels >= 0 ? args->refine.levels : kAutoLevels;
            options.refine.limit = true;
            options.adaptive = !args->uniform;
            if (!args->refine.space.empty()) options.space = probe.space;  // else each layer's own
            options.threads = args->refine.threads > 1 ? args->refine.threads : 0;
            if (!args->view.empty()) options.view = parse_view(args->view);
            options.width = args->width;
            options.height = args->height;
            const Image image = render_layers(picture, options, &warnings);
            warn_all(warnings);
            if (args->verbose)
              std::cerr << "surf2d: " << args->output << ": " << picture.layers.size() << " layers, " << image.width
                        << "x" << image.height << "\n";
            write_png(image, args->output, args->sixteen_bit ? 16 : 8, args->compression);
            return 0;
          }
        }
#endif
        std::string ext = std::filesystem::path(args->output).extension().string();
        for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        const VectorFormat vformat = vector_format_of(args->output);
        if (vformat != VectorFormat::None) {
          if (args->sixteen_bit) throw ArgumentError("--16bit applies to PNG output only");
          std::optional<View> view;
          if (!args->view.empty()) view = parse_view(args->view);
          if (args->refine.levels >= 0)
            warn("--levels does not apply to vector output (the patches are the limit surface); "
                 "--patch-level chooses the level they come from");
          check_output_path(args->output, "-o");
          std::optional<SourcePage> source_page;  // an SVG input: its page is the default
          MeshWithEdits file = load_mesh_with_edits(args->input, &source_page);
          std::optional<int> width = args->width;
          if (source_page && !view) view = View{source_page->x0, source_page->y0, source_page->x1, source_page->y1};
          if (source_page && !width && !args->height) width = static_cast<int>(std::lround(source_page->width_px));
          RefineArgs ra = args->refine;
          const RefineOptions refine = refine_options(ra, file.mesh);
          write_vector_output(file, refine, args->vector, args->input, args->output, vformat, view, width,
                              args->height);
          return 0;
        }
        if (ext != ".png")
          throw ArgumentError("-o: the output must be a *.png, *.pdf, *.ps, *.eps or *.svg file, not '" + args->output + "'");
        check_output_path(args->output, "-o");
        std::optional<SourcePage> source_page;  // an SVG input: its page is the default view and size
        MeshWithEdits file = load_mesh_with_edits(args->input, &source_page);
        Mesh& mesh = file.mesh;
        RenderOptions options;
        options.refine = refine_options(args->refine, mesh);
        options.refine.levels = args->refine.levels >= 0 ? args->refine.levels : kAutoLevels;
        options.refine.limit = true;
        options.adaptive = !args->uniform;
        options.space = mesh.space;
        options.threads = args->refine.threads > 1 ? args->refine.threads : 0;
        if (!args->view.empty()) options.view = parse_view(args->view);
        else if (source_page) options.view = View{source_page->x0, source_page->y0, source_page->x1, source_page->y1};
        options.width = args->width;
        options.height = args->height;
        if (!options.width && !options.height)
          options.width = source_page ? std::max(1, static_cast<int>(std::lround(source_page->width_px))) : kCliDefaultWidth;
        if (file.edits.max_level() > kMaxLevels)
          throw InputError(args->input + ": " + file.edits.deepest_text() + " lies deeper than level " +
                           std::to_string(kMaxLevels) + ", the deepest surf2d refines; remove it from \"edits\"");
        {
          const RenderPlan plan = plan_render(mesh, file.edits, options);
          RefineOptions r = options.refine;
          r.levels = plan.levels;
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the mesh", mesh_bytes(mesh));
          add_refinement(e, mesh, r);
          e.add("the " + std::to_string(plan.width) + "x" + std::to_string(plan.height) + " image",
                image_bytes(plan.width, plan.height, args->sixteen_bit ? 16 : 8));
          Blame blame;
          if (plan.edits_deeper) {
            blame.prefix = args->input + ": " + file.edits.deepest_text() + " needs " + std::to_string(r.levels) +
                           " refinement levels";
            blame.suffix = " (or remove the deepest edits from \"edits\")";
          }
          guard_memory(e, "rendering", blame);
        }
        // Edits live at given levels: render() refines at least that deep and
        // applies them between the levels.
        Warnings warnings;
        Image image;
        try {
          image = render(mesh, file.edits, options, &warnings);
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
        write_png(image, args->output, args->sixteen_bit ? 16 : 8, args->compression);
        return 0;
      };
    },
    "use fewer --levels or a smaller --width/--height"}};

}  // namespace
}  // namespace surf2d::app
