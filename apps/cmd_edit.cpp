// surf2d edit IN -o OUT: adds a multi-resolution edit (edits/, docs/edits.md)
// or changes a directional colour weight, and writes the mesh with its edits.
// surf2d-modules: subdivide edits
#include <CLI/CLI.hpp>

#include <climits>
#include <cmath>
#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/validators.h"
#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "edits/edits.h"
#include "edits/edits_json.h"
#include "edits/evaluator.h"
#include "halfedge/io.h"
#include "edits/mesh_file.h"

namespace surf2d::app {
namespace {

struct Args {
  std::string input, output;
  std::optional<int> level, vertex;
  std::string move, color, scheme;
  bool pin = false, clear = false, quiet = false;
  std::vector<std::string> weights;
  std::vector<std::string> corners;
};


std::string number_text(double d) {
  std::ostringstream os;
  os << d;
  return os.str();
}

int as_index(double d, const std::string& option) {
  if (d != std::floor(d) || d < 0 || d > 2147483647.0)
    throw ArgumentError(option + ": " + number_text(d) + " is not a vertex index (a whole number 0 .. 2^31-1)");
  return static_cast<int>(d);
}

/// "VERTEX,S" of --corner: S a number >= 0 or "inf".
std::pair<int, double> parse_corner(const std::string& text) {
  const std::string shape = "VERTEX,S with S a number >= 0 or inf";
  const size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw ArgumentError("--corner: expected " + shape + ", got '" + text + "'");
  const std::optional<double> v = parse_finite(text.substr(0, comma));
  if (!v) throw ArgumentError("--corner " + text + ": '" + text.substr(0, comma) + "' is not a vertex index");
  std::string s = text.substr(comma + 1);
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  double sharpness = 0;
  if (s == "inf" || s == "INF" || s == "Inf") {
    sharpness = kInfiniteSharpness;
  } else {
    const std::optional<double> d = parse_finite(s);
    if (!d || *d < 0)
      throw ArgumentError("--corner " + text + ": '" + s + "' is not a sharpness (a number >= 0 or inf)");
    sharpness = *d;
  }
  return {as_index(*v, "--corner " + text), sharpness};
}

CommandRegistration reg{{
    "edit",
    "Add a multi-resolution edit (move / colour a vertex of any level) or set a colour weight",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<Args>();
      sub.add_option("input", args->input, "mesh (*.gmesh.json keeps its edits; OBJ/PLY/OFF have none)")->required();
      sub.add_option("-o,--output", args->output, "output mesh (*.gmesh.json to store edits)")->required();
      sub.add_option("--level,-k", args->level, "level of the edited vertex (0 = control mesh)")->check(integer_range(0, kMaxLevels));
      sub.add_option("--vertex,-i", args->vertex, "vertex index at that level")->check(integer_range(0, INT_MAX));
      sub.add_option("--move", args->move, "position offset dx,dy added to the vertex's edit");
      sub.add_option("--color", args->color, "colour #rrggbb the vertex takes at its level (an offset edit)");
      sub.add_flag("--pin", args->pin, "with --color: the limit colour at the vertex is exactly the colour (pin edit)");
      sub.add_flag("--clear", args->clear, "remove the vertex's edit (before --move / --color)");
      sub.add_option("--weight", args->weights, "FROM,TO,d: directional colour weight of control edge FROM->TO (repeatable)");
      sub.add_option("--corner", args->corners,
                     "VERTEX,S: corner sharpness of control vertex VERTEX: inf (the surface keeps the vertex as a "
                     "corner), a number > 0 (semi-sharp: a corner for about S levels, then smoothed) or 0 (none) "
                     "(repeatable; the last value of a vertex counts)");
      sub.add_option("--scheme", args->scheme,
                     "numbering of levels >= 1 for a mesh without edits: ternary (default), binary, catmull-clark")
          ->check(one_of({"ternary", "binary", "catmull-clark"}));
      sub.add_flag("-q,--quiet", args->quiet, "do not print the summary or the progress");
      return [args] {
        const bool vertex_edit = !args->move.empty() || !args->color.empty() || args->clear;
        if (vertex_edit && (!args->level || !args->vertex))
          throw ArgumentError("--move, --color and --clear need --level K and --vertex I");
        if (args->pin && args->color.empty()) throw ArgumentError("--pin needs --color #rrggbb");
        if (!vertex_edit && args->weights.empty() && args->corners.empty() && !corners_option())
          throw ArgumentError("nothing to do: give --move, --color, --clear, --weight, --corner or --corners");
        std::vector<std::pair<int, double>> corners;
        for (const std::string& c : args->corners) corners.push_back(parse_corner(c));
        std::optional<Color3> color;
        if (!args->color.empty()) {
          color = parse_hex_color(args->color);
          if (!color) throw ArgumentError("--color: '" + args->color + "' is not a colour (use #rrggbb)");
        }
        std::optional<Vec2> move;
        if (!args->move.empty()) {
          const auto d = parse_numbers(args->move, 2, "--move", "dx,dy");
          for (double c : d)
            if (std::fabs(c) > kMaxEditMove)
              throw ArgumentError("--move " + args->move + ": " + number_text(c) + " is absurd (|dx|, |dy| <= " +
                                  number_text(kMaxEditMove) + ")");
          move = Vec2{d[0], d[1]};
        }
        const FileFormat out_format = format_from_path(args->output);  // usage error before reading
        if (!args->weights.empty() && out_format != FileFormat::Json)
          throw ArgumentError("-o " + args->output + ": OBJ, PLY and OFF cannot store the directional weights "
                              "--weight sets; save as *.gmesh.json");
        if ((!corners.empty() || corners_option()) && out_format != FileFormat::Json)
          throw ArgumentError("-o " + args->output + ": OBJ, PLY and OFF cannot store the corner sharpness " +
                              (corners.empty() ? "--corners" : "--corner") + " sets; save as *.gmesh.json");
        check_output_path(args->output, "-o");

        MeshWithEdits file = load_mesh_with_edits(args->input);
        if (out_format != FileFormat::Json) {
          const std::string lost = lost_in_conversion(file);
          if (!lost.empty())
            throw InputError("-o " + args->output + ": this format cannot store the " + lost + " of " + args->input +
                             "; nothing was written. Save as *.gmesh.json (then 'surf2d convert --lossy' if you "
                             "really want to drop them)");
        }
        // The weights are judged in their final state, whatever the order of
        // the --weight options: every halfedge given is first cleared, then
        // set (checked) in order, so each pair's sum is checked once both
        // sides have their final values.
        for (const std::string& w : args->weights) {
          const auto d = parse_numbers(w, 3, "--weight", "FROM,TO,d");
          const int from = as_index(d[0], "--weight"), to = as_index(d[1], "--weight");
          if (from < file.mesh.num_vertices() && to < file.mesh.num_vertices() && has_edge(file.mesh, from, to))
            file.mesh.set_weight(from, to, 0);
        }
        for (size_t i = 0; i < args->weights.size(); ++i) {
          const std::string& w = args->weights[i];
          const auto d = parse_numbers(w, 3, "--weight", "FROM,TO,d");
          bool later = false;  // the same halfedge given again: the last value counts
          for (size_t j = i + 1; j < args->weights.size(); ++j) {
            const auto e = parse_numbers(args->weights[j], 3, "--weight", "FROM,TO,d");
            later = later || (e[0] == d[0] && e[1] == d[1]);
          }
          if (later) continue;
          try {
            set_weight_checked(file.mesh, as_index(d[0], "--weight"), as_index(d[1], "--weight"), d[2]);
          } catch (const ArgumentError& e) {
            throw ArgumentError("--weight " + w + ": " + e.what() +
                                (has_edge(file.mesh, as_index(d[0], "--weight"), as_index(d[1], "--weight"))
                                     ? ""
                                     : "; give the two vertices of an edge of a control face"));
          }
        }
        for (const auto& [v, s] : corners) {
          try {
            set_corner_checked(file.mesh, v, s);
          } catch (const ArgumentError& e) {
            throw ArgumentError("--corner: " + std::string(e.what()));
          }
        }
        if (!vertex_edit) {
          write_mesh_with_edits(file.mesh, file.edits, args->output);
          if (!args->quiet) {
            std::cout << args->output << ": ";
            if (!args->weights.empty()) std::cout << args->weights.size() << " weight(s) set";
            if (!corners.empty() || corners_option())
              std::cout << (args->weights.empty() ? "" : ", ") << file.mesh.corners.size()
                        << " corner vertex(es) in the mesh";
            std::cout << "\n";
          }
          return 0;
        }

        RefineOptions options;
        if (!file.edits.empty())
          options.scheme = file.edits.scheme;
        else if (!args->scheme.empty())
          options.scheme = *parse_scheme(args->scheme);
        if (!args->scheme.empty() && !file.edits.empty() && *parse_scheme(args->scheme) != file.edits.scheme)
          throw ArgumentError("--scheme " + args->scheme + ": the file's edits are numbered for the " +
                              to_string(file.edits.scheme) + " scheme");
        const int level = *args->level, vertex = *args->vertex;
        // Only the levels the edits need (the edited one and the deepest
        // existing edit), no limit pass: the stored edits do not depend on them.
        options.levels = std::max(level, file.edits.max_level());
        options.limit = false;
        const bool file_deeper = file.edits.max_level() > level;
        if (file_deeper && file.edits.max_level() > kMaxLevels)
          throw InputError(args->input + ": " + file.edits.deepest_text() + " lies deeper than level " +
                           std::to_string(kMaxLevels) + ", the deepest surf2d refines; remove it from \"edits\"");
        {
          MemoryEstimate e;
          e.add("the program", baseline_bytes()).add("the mesh", mesh_bytes(file.mesh));
          // the evaluator keeps every level's positions and colours besides the tables
          add_refinement(e, file.mesh, options, 1.5);
          Blame blame;
          if (file_deeper) {
            blame.prefix = args->input + ": " + file.edits.deepest_text() + " needs " +
                           std::to_string(options.levels) + " refinement levels";
            blame.suffix = " (or remove the deepest edits from \"edits\")";
          } else {
            blame.usage = true;
            blame.prefix = "--level " + std::to_string(level);
          }
          guard_memory(e, "editing", blame);
        }
        std::optional<EditEvaluator> evaluated;
        try {
          evaluated.emplace(file.mesh, file.edits, options);
        } catch (const ArgumentError& e) {
          // Too large to refine (the estimate is in the message): name who asked for it.
          if (file_deeper)
            throw InputError(args->input + ": " + file.edits.deepest_text() + " needs " +
                             std::to_string(options.levels) + " refinement levels: " + e.what() +
                             " (remove the deepest edits from \"edits\")");
          throw ArgumentError("--level " + std::to_string(level) + ": " + e.what());
        }
        EditEvaluator& eval = *evaluated;
        warn_all(eval.problems(), args->input);
        const int level_size = eval.topology(level).num_vertices;
        if (vertex >= level_size)
          throw ArgumentError("--vertex " + std::to_string(vertex) + ": level " + std::to_string(level) + " of " +
                              args->input + " has " + std::to_string(level_size) + " vertices (0.." +
                              std::to_string(level_size - 1) + ")");
        VertexEdit e = args->clear ? VertexEdit{} : eval.edits().get(level, vertex);
        if (move) {
          e.move = e.move + *move;
          if (!(std::fabs(e.move.x) <= kMaxEditMove && std::fabs(e.move.y) <= kMaxEditMove))
            throw ArgumentError("--move " + args->move + ": the vertex's move would become (" +
                                number_text(e.move.x) + ", " + number_text(e.move.y) + "), beyond " +
                                number_text(kMaxEditMove));
        }
        if (args->clear || move) eval.set_edit(level, vertex, e);  // range checks, and colours see the move
        if (color) {
          try {
            e = color_edit(eval, level, vertex, *color, args->pin ? ColorEditMode::Pin : ColorEditMode::Offset);
            eval.set_edit(level, vertex, e);
          } catch (const ArgumentError& err) {
            if (file.edits.space == file.mesh.space) throw;
            throw InputError(args->input + ": " + err.what() + ": the file's edits are in " +
                             to_string(file.edits.space) + " but the mesh's \"color_space\" is " +
                             to_string(file.mesh.space) + "; make the two agree (or remove the other "
                             "colour offsets) before adding colour edits");
          }
        }
        write_mesh_with_edits(eval.control(), eval.edits(), args->output);
        if (!args->quiet) {
          const VertexEdit& now = eval.edits().get(level, vertex);
          std::cout << args->output << ": level " << level << " vertex " << vertex << ": move (" << now.move.x
                    << ", " << now.move.y << "), colour " << to_string(now.color_mode) << "; " << eval.edits().size()
                    << " edit(s) in " << to_string(eval.edits().scheme) << " numbering\n";
        }
        return 0;
      };
    },
    "edit a coarser --level", /*progress=*/true}};

}  // namespace
}  // namespace surf2d::app
