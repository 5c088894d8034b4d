// surf2d convert IN OUT [--binary]: between the native JSON format and
// OBJ / PLY / OFF (formats chosen by the file names), and to the limit
// surface as vector graphics (PDF, PS, EPS: tensor-product patches).
// surf2d-modules: edits subdivide interchange
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>

#include "edits/mesh_file.h"

#include "apps/command.h"
#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "apps/vector_output.h"
#include "halfedge/io.h"

namespace surf2d::app {
namespace {

struct ConvertArgs {
  std::string input, output;
  bool binary = false;
  RefineArgs refine;
  VectorArgs vector;
  std::optional<int> width, height;
  std::string view;
  bool lossy = false;
};

CommandRegistration reg{{
    "convert",
    "Convert a gradient mesh between formats (*.gmesh.json, *.obj, *.ply, *.off), or write its limit surface "
    "as vector graphics (*.pdf, *.ps, *.eps, *.svg)",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<ConvertArgs>();
      sub.add_option("input", args->input,
                     "input mesh (also the Lieng 2017 OFF and FASH OBJ dialects, an SVG with one mesh gradient; "
                     "'-': standard input)")
          ->required();
      sub.add_option("output,-o,--output", args->output,
                     "output (second positional, or -o as in the other commands); format from the extension: a mesh "
                     "(*.gmesh.json, *.obj, *.ply, *.off; '-': standard output, native JSON) or the limit surface "
                     "(*.pdf, *.ps, *.eps, *.svg: SVG 2 mesh gradients)")
          ->required();
      sub.add_flag("--binary", args->binary, "PLY output: binary_little_endian instead of ascii");
      sub.add_option("--scheme", args->refine.scheme, "vector output: initial subdivision step (ternary, binary, catmull-clark)")
          ->check(CLI::IsMember({"ternary", "binary", "catmull-clark"}))
          ->capture_default_str();
      sub.add_option("--space", args->refine.space, "vector output: working colour space (lab, srgb, linear)")
          ->check(CLI::IsMember({"lab", "srgb", "linear"}));
      sub.add_flag("--interpolate-positions", args->refine.interpolate_positions,
                   "vector output: limit projection (the surface passes through the control points)");
      add_vector_options(sub, args->vector, false);
      sub.add_option("--width,-W", args->width, "vector output: page width in CSS pixels (default: the view's size)")
          ->check(CLI::Range(1, kMaxImageSide));
      sub.add_option("--height,-H", args->height, "vector output: page height in CSS pixels")
          ->check(CLI::Range(1, kMaxImageSide));
      sub.add_option("--view", args->view,
                     "vector output: mesh rectangle on the page, x0,y0,x1,y1 (default: bounding box + 5%)");
      sub.add_flag("--lossy", args->lossy,
                   "write OBJ/PLY/OFF even though they cannot store the input's weights, creases, working colour "
                   "space or edits (which are then dropped); without it such a conversion is refused");
      return [args] {
        const VectorFormat vformat = is_stdio(args->output) ? VectorFormat::None : vector_format_of(args->output);
        if (vformat != VectorFormat::None) {
          if (args->binary) throw ArgumentError("--binary applies to PLY output only, not '" + args->output + "'");
          std::optional<View> view;
          if (!args->view.empty()) {
            const std::vector<double> v = parse_numbers(args->view, 4, "--view", "four numbers x0,y0,x1,y1");
            view = View{v[0], v[1], v[2], v[3]};
            validate_view(*view);
          }
          check_output_path(args->output, "output");
          std::optional<SourcePage> source_page;  // an SVG input: its page is the default
          MeshWithEdits file = load_mesh_with_edits(args->input, &source_page);
          write_vector_page(file, args->refine, args->vector, source_page, view, args->width, args->height,
                            args->input, args->output, vformat);
          return 0;
        }
        // ("-": standard output, in the native JSON)
        const FileFormat out_format = is_stdio(args->output) ? FileFormat::Json : format_from_path(args->output);
        if (args->binary && out_format != FileFormat::Ply)
          throw ArgumentError("--binary applies to PLY output only, not '" + args->output + "'");
        check_output_path(args->output, "output");
        MeshWithEdits file = load_mesh_with_edits(args->input);
        const Mesh& mesh = file.mesh;
        {
          // The output's text is built in memory (a growing stream: up to twice its size).
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the mesh", mesh_bytes(mesh));
          e.add("the output's text", 2 * (80.0 * mesh.num_vertices() + 8.0 * static_cast<double>(mesh.face_vertices.size())));
          guard_memory(e, "writing " + args->output);
        }
        if (out_format != FileFormat::Json) {
          // OBJ, PLY and OFF carry positions, colours and faces only: dropping
          // the rest needs the user's consent (--lossy), else nothing is written.
          const std::string lost = lost_in_conversion(file);
          if (!lost.empty() && !args->lossy)
            throw InputError(args->output + ": this format cannot store the " + lost + " of " + args->input +
                             "; nothing was written. Convert to *.gmesh.json to keep them, or add --lossy to "
                             "write the file without them");
          if (!lost.empty()) warn(args->output + ": --lossy: the " + lost + " of " + args->input + " are dropped");
        }
        if (is_stdio(args->output)) {
          write_stdout(format_mesh_with_edits(mesh, file.edits, file.page));
        } else if (out_format == FileFormat::Json) {
          write_mesh_with_edits(mesh, file.edits, args->output, file.page);  // keeps the edits and the page exactly
        } else {
          WriteOptions options;
          options.ply_binary = args->binary;
          write_mesh(mesh, args->output, options);
        }
        return 0;
      };
    },
    "for vector output, a larger --tolerance or a lower --patch-level", /*progress=*/true}};

}  // namespace
}  // namespace surf2d::app
