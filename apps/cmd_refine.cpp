// surf2d refine IN -o OUT: writes the refined mesh (sRGB-encoded colours,
// numbered as in subdivide/refine.h: the first N vertices descend from the N
// control vertices).
// surf2d-modules: subdivide edits
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>

#include "apps/command.h"
#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "core/format.h"
#include "halfedge/io.h"
#include "halfedge/validate.h"
#include "edits/applied_edits.h"
#include "edits/mesh_file.h"
#include "subdivide/refine.h"

namespace surf2d::app {
namespace {

struct Args {
  std::string input, output;
  RefineArgs refine;
  bool binary = false;
  bool quiet = false;
  bool lossy = false;
};

CommandRegistration reg{{
    "refine",
    "Refine a gradient mesh and write the refined mesh (*.gmesh.json, *.obj, *.ply, *.off)",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<Args>();
      sub.add_option("input", args->input, "control mesh")->required();
      sub.add_option("-o,--output", args->output, "output mesh; format from the extension")->required();
      add_refine_options(sub, args->refine, /*with_limit=*/true);
      sub.add_flag("--binary", args->binary, "PLY output: binary_little_endian instead of ascii");
      sub.add_flag("-q,--quiet", args->quiet, "do not print the size summary or the progress");
      sub.add_flag("--lossy", args->lossy,
                   "OBJ/PLY/OFF output of a mesh with corner colours (colour seams): write the vertex colours only");
      return [args] {
        // ("-": standard output, in the native JSON; the summary then goes to stderr)
        const FileFormat out_format = is_stdio(args->output) ? FileFormat::Json : format_from_path(args->output);
        if (args->binary && out_format != FileFormat::Ply)
          throw ArgumentError("--binary applies to PLY output only, not '" + args->output + "'");
        check_output_path(args->output, "-o");
        if (same_file(args->input, args->output))
          throw ArgumentError("-o " + args->output + ": is the input; refine would replace the control mesh (and "
                              "its edits) with the refined mesh. Write to another file");
        MeshWithEdits file = load_mesh_with_edits(args->input);
        Mesh& control = file.mesh;
        // (a refined mesh keeps its colour seams as corner colours, which only the native format stores)
        if (control.has_corner_colors() && out_format != FileFormat::Json && !args->lossy)
          throw InputError("-o " + args->output + ": this format cannot store the colour seams (corner colours) of " +
                           args->input + "; nothing was written. Write *.gmesh.json, or add --lossy to keep the "
                           "vertex colours only");
        RefineOptions options = refine_options(args->refine, control);
        {
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the mesh", mesh_bytes(control));
          add_refinement(e, control, options);
          e.add("the refined mesh's file", write_refined_bytes(control, options));
          guard_memory(e, "refining");
        }
        // Multi-resolution edits are applied between the levels; an edit
        // deeper than --levels, or one whose target is gone, is reported.
        Warnings problems;
        const RefinedMesh refined = refine(control, file.edits, options, &problems);
        warn_all(problems, args->input);
        Mesh out = to_mesh(refined, control.corner_colors.interpolation);
        // Never a file the readers refuse (the rest of what validate() checks
        // holds by construction; faces of zero area are read with a warning).
        for (int v = 0; v < out.num_vertices(); ++v) {
          const Vec2 p = out.positions[v];
          if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate))
            throw InputError(args->input + ": refined vertex " + std::to_string(v) + " of level " +
                             std::to_string(refined.level) + " lies at (" + format_number(p.x, 17) + ", " +
                             format_number(p.y, 17) + "), beyond surf2d's coordinate range of +-1e15 (its edits "
                             "move it there, or weights above 1 near the range's edge), so no surf2d command could "
                             "read the refined mesh back; nothing was written. Make the edits' moves smaller, or "
                             "scale the mesh");
        }
        {
          int zero = 0;
          for (int f = 0; f < out.num_faces(); ++f) zero += face_has_zero_area(out, f);
          if (zero == out.num_faces())
            throw InputError(args->input + ": every refined face of level " + std::to_string(refined.level) +
                             " has zero area (its edits move the vertices onto a line), so no surf2d command could "
                             "read the refined mesh back; nothing was written. Move the edited vertices apart");
        }
        if (out.has_corner_colors() && out_format != FileFormat::Json)
          warn(args->output + ": --lossy: the corner colours (colour seams) of the refined mesh are dropped");
        WriteOptions write;
        write.ply_binary = args->binary;
        // (the refined mesh draws the same picture: a page it came from stays, in *.json)
        if (is_stdio(args->output)) write_stdout(format_mesh_with_edits(out, Edits{}, file.page));
        else if (file.page && out_format == FileFormat::Json) write_mesh_with_edits(out, Edits{}, args->output, file.page);
        else write_mesh(out, args->output, write);
        if (!args->quiet)
          (is_stdio(args->output) ? std::cerr : std::cout) << args->output << ": level " << refined.level << " (" << to_string(options.scheme)
                    << ", " << to_string(refined.space) << "), " << refined.num_vertices() << " vertices, "
                    << refined.num_faces() << " faces; vertices 0.." << refined.num_control_vertices - 1
                    << " descend from the control vertices\n";
        return 0;
      };
    },
    "use fewer --levels", /*progress=*/true}};

}  // namespace
}  // namespace surf2d::app
