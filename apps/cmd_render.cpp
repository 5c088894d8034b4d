// surf2d render IN -o OUT.png: refine the gradient mesh and rasterise it.
// surf2d-modules: subdivide gradmesh edits offset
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
#include "core/enum_names.h"
#include "gradmesh/png.h"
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
  RefineArgs refine;
  bool levels_given = false;
  std::optional<int> width, height;
  std::string view;
  bool sixteen_bit = false;
  bool verbose = false;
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
/// is set, for colour_by_height() after rendering.
MeshWithEdits load_render_input(const std::string& path, std::optional<offset::HeightMesh>& heights) {
  try {
    return load_mesh_with_edits(path);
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
  warn_all(warnings, path);
  std::cerr << "surf2d render: " << path << ": " << meshes.size() << " control mesh(es) of `surf2d offset`, "
            << "coloured by height from " << heights->lo << " (dark violet) to " << heights->hi << " (yellow)\n";
  return file;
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

/// -W and -H both given: without --view the default view is widened (or
/// heightened) about its centre to the image's aspect, so the mesh is
/// letterboxed, never stretched; with a --view of another aspect the picture
/// is stretched as asked, with a warning saying by how much.
void fit_view_to_size(RenderOptions& options, const Mesh& mesh, const std::string& input) {
  if (!options.width || !options.height || mesh.num_vertices() == 0) return;
  const double image_aspect = static_cast<double>(*options.width) / *options.height;
  if (!options.view) {
    View v = default_view(mesh);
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

CommandRegistration reg{{
    "render",
    "Render a gradient mesh to a PNG image",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<Args>();
      sub.add_option("input", args->input, "control mesh (*.gmesh.json, *.obj, *.ply, *.off)")->required();
      sub.add_option("-o,--output", args->output, "output image (*.png; '-': standard output)")->required();
      args->refine.levels = -1;  // automatic unless --levels is given
      add_refine_options(sub, args->refine, /*with_limit=*/false);
      sub.add_option("--width,-W", args->width, "image width in pixels (default: from --height and the view's aspect, else 800)")
          ->check(integer_range(1, kMaxImageSide));
      sub.add_option("--height,-H", args->height, "image height in pixels (default: from the width and the view's aspect)")
          ->check(integer_range(1, kMaxImageSide));
      sub.add_option("--view", args->view,
                     "mesh rectangle shown, x0,y0,x1,y1 (y down); default: control bounding box + 5% margin");
      sub.add_flag("--16bit", args->sixteen_bit, "write 16 bits per channel");
      sub.add_flag("-v,--verbose", args->verbose, "print the chosen view, size and levels");
      return [args] {
        const std::string ext = ascii_lower(std::filesystem::path(args->output).extension().string());
        if (ext != ".png" && !is_stdio(args->output))
          throw ArgumentError("-o: the output must be a *.png file, not '" + args->output + "'");
        check_output_path(args->output, "-o");
        std::optional<offset::HeightMesh> heights;
        MeshWithEdits file = load_render_input(args->input, heights);
        Mesh& mesh = file.mesh;
        RenderOptions options;
        options.refine = refine_options(args->refine, mesh);
        options.refine.levels = args->refine.levels >= 0 ? args->refine.levels : kAutoLevels;
        options.refine.limit = true;
        options.space = mesh.space;
        if (!args->view.empty()) options.view = parse_view(args->view);
        options.width = args->width;
        options.height = args->height;
        if (!options.width && !options.height) options.width = kCliDefaultWidth;
        fit_view_to_size(options, mesh, args->input);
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
                    << ", " << plan.levels << " levels (" << to_string(options.refine.scheme) << ", "
                    << to_string(plan.space) << ")\n";
        }
        if (heights) color_by_height(image);
        if (is_stdio(args->output)) {  // a pipeline: the PNG on standard output
          const std::vector<unsigned char> png = encode_png(image, args->sixteen_bit ? 16 : 8);
          write_stdout(std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
        } else {
          write_png(image, args->output, args->sixteen_bit ? 16 : 8);
        }
        return 0;
      };
    },
    "use fewer --levels or a smaller --width/--height", /*progress=*/true}};

}  // namespace
}  // namespace surf2d::app
