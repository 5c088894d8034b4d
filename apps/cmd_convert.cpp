// surf2d convert IN OUT [--binary]: between the native JSON format and
// OBJ / PLY / OFF (formats chosen by the file names).
// surf2d-modules: edits
#include <CLI/CLI.hpp>

#include <iostream>

#include "edits/mesh_file.h"

#include "apps/command.h"
#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "halfedge/io.h"

namespace surf2d::app {
namespace {

struct ConvertArgs {
  std::string input, output;
  bool binary = false;
  bool lossy = false;
};

CommandRegistration reg{{
    "convert",
    "Convert a gradient mesh between formats (*.gmesh.json, *.obj, *.ply, *.off)",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<ConvertArgs>();
      sub.add_option("input", args->input, "input mesh")->required();
      sub.add_option("output", args->output, "output mesh; format from the extension ('-': standard output, native JSON; input '-': standard input)")->required();
      sub.add_flag("--binary", args->binary, "PLY output: binary_little_endian instead of ascii");
      sub.add_flag("--lossy", args->lossy,
                   "write OBJ/PLY/OFF even though they cannot store the input's weights, creases, working colour "
                   "space or edits (which are then dropped); without it such a conversion is refused");
      return [args] {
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
          write_stdout(format_mesh_with_edits(mesh, file.edits));
        } else if (out_format == FileFormat::Json) {
          write_mesh_with_edits(mesh, file.edits, args->output);  // keeps the edits exactly
        } else {
          WriteOptions options;
          options.ply_binary = args->binary;
          write_mesh(mesh, args->output, options);
        }
        return 0;
      };
    }}};

}  // namespace
}  // namespace surf2d::app
