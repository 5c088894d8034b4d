// surf2d check IN: validates a gradient mesh and prints a report (counts, face
// sizes, valences, boundary loops, components, creases, weights that fold, and
// folds of the refined surface). Exit 1 when the mesh is invalid.
// surf2d-modules: subdivide gradmesh
#include <CLI/CLI.hpp>

#include <iostream>

#include "apps/command.h"
#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "gradmesh/folds.h"
#include "halfedge/analysis.h"
#include "subdivide/fvar.h"
#include "subdivide/refine.h"

namespace surf2d::app {
namespace {

struct Args {
  std::string input;
  RefineArgs refine;
  bool no_folds = false;
};

CommandRegistration reg{{
    "check",
    "Validate a gradient mesh and report its topology, weights, creases and folds",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<Args>();
      sub.add_option("input", args->input, "mesh (*.gmesh.json, *.obj, *.ply, *.off)")->required();
      add_refine_options(sub, args->refine, /*with_limit=*/false);
      sub.get_option("--levels")->description("refinement steps of the fold test");
      sub.add_flag("--no-folds", args->no_folds, "skip the fold test of the refined surface");
      return [args] {
        Mesh mesh = load_mesh(args->input, "check");  // throws (exit 1) when invalid
        const RefineOptions options = refine_options(args->refine, mesh);
        {
          RefineOptions fold_options = options;
          fold_options.limit = true;
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the mesh", mesh_bytes(mesh));
          const double analysis = analysis_bytes(mesh), folds = args->no_folds ? 0 : refine_bytes(mesh, fold_options);
          // (the fold test refines: "--no-folds" is the way out when it is too large)
          if (analysis >= folds) e.add("the analysis", analysis);
          else add_refinement(e, mesh, fold_options);
          guard_memory(e, "checking");
        }
        const MeshReport report = analyze(mesh);
        std::cout << args->input << ":\n" << format_report(report);
        if (mesh.has_corner_colors()) {  // (a line of its own: reports of other meshes are unchanged)
          const FVarMesh fv = build_fvar_mesh(mesh, options.corner_rule);
          std::cout << "corner colours: " << mesh.corner_colors.corners.size() << " corners set, "
                    << mesh.corner_colors.colors.size() << " in the table; " << fv.mesh.num_vertices()
                    << " colour values at " << mesh.num_vertices() << " vertices; seams: " << fv.seam_edges
                    << " edges, " << fv.seam_vertices << " vertices (interpolation "
                    << to_string(mesh.corner_colors.interpolation) << ")\n";
        }
        if (options.scheme == Scheme::Binary) {  // (a line of its own, only for this scheme)
          int above = 0;
          for (const auto& [key, d] : mesh.weights) above += d > 1.0;
          if (above > 0)
            std::cout << "binary scheme: " << above << " weight" << (above == 1 ? "" : "s")
                      << " above 1 (its range is [0, 1], dissertation §6.3.2): the refined control nets fold there"
                         " (faces inverted or of zero area; they read back with a warning); the fold test below"
                         " tests the surface\n";
        }
        std::cout << std::flush;
        int problems = 0;
        // (each folding weight pair was already warned about, once, by the reader's
        // validation: it only counts here)
        problems += static_cast<int>(report.folding_edges.size());
        if (!args->no_folds) {
          RefineOptions fold_options = options;
          fold_options.limit = true;
          const RefinedMesh refined = refine(mesh, fold_options);
          const std::vector<int> folds = detect_folds(refined);
          std::cout << "folds: " << folds.size() << " of " << refined.num_faces() << " refined faces (level "
                    << refined.level << ", " << to_string(options.scheme) << ")\n";
          if (!folds.empty()) {
            std::cout << std::flush;
            warn(args->input + ": " + fold_warning(refined, folds, &mesh));
            ++problems;
          }
        }
        std::cout << (problems == 0 ? "valid\n" : "valid, with warnings\n");
        return 0;
      };
    },
    "use fewer --levels, or --no-folds", /*progress=*/true}};

}  // namespace
}  // namespace surf2d::app
