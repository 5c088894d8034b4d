// surf2d edit IN -o OUT: adds a multi-resolution edit (edits/, docs/edits.md)
// or changes a directional colour weight, and writes the mesh with its edits.
// surf2d-modules: subdivide edits
#include <CLI/CLI.hpp>

#include <climits>
#include <cmath>
#include <iostream>
#include <map>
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
  std::vector<std::string> corner_colors, seams;
  std::string seam_color, fvar_interpolation;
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

/// The table entry of `c` in the mesh's corner colours (an existing entry of
/// exactly that colour, else a new one).
int corner_color_entry(Mesh& mesh, Color3 c) {
  auto& table = mesh.corner_colors.colors;
  for (size_t k = 0; k < table.size(); ++k)
    if (table[k] == c) return static_cast<int>(k);
  table.push_back(c);
  return static_cast<int>(table.size()) - 1;
}

/// The corner of control face f at vertex v, or -1.
int corner_of(const Mesh& mesh, int f, int v) {
  for (int c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c)
    if (mesh.face_vertices[c] == v) return c;
  return -1;
}

/// The faces of a mesh's halfedges: face_of(a, b) holds a -> b, or -1. O(C log C) to build.
class HalfedgeFaces {
 public:
  explicit HalfedgeFaces(const Mesh& mesh) {
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const auto fv = mesh.face(f);
      for (size_t k = 0; k < fv.size(); ++k) faces_[{fv[k], fv[(k + 1) % fv.size()]}] = f;
    }
  }
  int operator()(int a, int b) const {
    const auto it = faces_.find({a, b});
    return it == faces_.end() ? -1 : it->second;
  }

 private:
  std::map<std::pair<int, int>, int> faces_;
};

/// "F,V,COLOUR" of --corner-color: COLOUR #rrggbb, or "vertex" (the vertex's colour, no entry).
void apply_corner_color(Mesh& mesh, const std::string& text) {
  const std::string shape = "F,V,#rrggbb (face F, its vertex V, the corner's colour; or F,V,vertex to remove it)";
  const size_t c1 = text.find(','), c2 = c1 == std::string::npos ? c1 : text.find(',', c1 + 1);
  if (c2 == std::string::npos) throw ArgumentError("--corner-color: expected " + shape + ", got '" + text + "'");
  const std::optional<double> f = parse_finite(text.substr(0, c1)), v = parse_finite(text.substr(c1 + 1, c2 - c1 - 1));
  if (!f || !v) throw ArgumentError("--corner-color " + text + ": expected " + shape);
  const int face = as_index(*f, "--corner-color " + text), vertex = as_index(*v, "--corner-color " + text);
  if (face >= mesh.num_faces())
    throw ArgumentError("--corner-color " + text + ": the mesh has " + std::to_string(mesh.num_faces()) +
                        " faces (0.." + std::to_string(mesh.num_faces() - 1) + ")");
  if (corner_of(mesh, face, vertex) < 0) {
    std::string list;
    for (int u : mesh.face(face)) list += (list.empty() ? "" : ", ") + std::to_string(u);
    throw ArgumentError("--corner-color " + text + ": vertex " + std::to_string(vertex) + " is not a corner of face " +
                        std::to_string(face) + " (its vertices: " + list + ")");
  }
  const std::string colour = text.substr(c2 + 1);
  if (colour == "vertex") {
    mesh.corner_colors.corners.erase({face, vertex});
    return;
  }
  const std::optional<Color3> c = parse_hex_color(colour);
  if (!c) throw ArgumentError("--corner-color " + text + ": '" + colour + "' is not a colour (use #rrggbb, or vertex)");
  mesh.corner_colors.corners[{face, vertex}] = corner_color_entry(mesh, *c);
}

/// --seam V0,V1,..,Vn: the corners on the right of the path (the faces holding
/// its halfedges reversed, and those between them around each path vertex)
/// get their own colour: `colour`, or their vertex's colour. A path end inside
/// the mesh keeps one value (the seam ends there, a dart); an end on the
/// boundary is split up to the boundary. Returns the corners set.
int apply_seam(Mesh& mesh, const std::string& text, const std::optional<Color3>& colour) {
  std::vector<double> ids;
  {
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
      const std::optional<double> d = parse_finite(item);
      if (!d) throw ArgumentError("--seam: '" + item + "' is not a vertex index (expected V0,V1,...)");
      ids.push_back(*d);
    }
  }
  if (ids.size() < 2) throw ArgumentError("--seam " + text + ": give at least two vertices (a path of control edges)");
  std::vector<int> path;
  for (double d : ids) {
    path.push_back(as_index(d, "--seam " + text));
    if (path.back() >= mesh.num_vertices())
      throw ArgumentError("--seam " + text + ": vertex " + std::to_string(path.back()) + " out of range (the mesh has " +
                          std::to_string(mesh.num_vertices()) + ")");
  }
  const int n = static_cast<int>(path.size());
  const HalfedgeFaces face_of_halfedge(mesh);
  std::vector<int> right(n - 1);  // the face right of each path edge: holding path[i+1] -> path[i]
  for (int i = 0; i + 1 < n; ++i) {
    right[i] = face_of_halfedge(path[i + 1], path[i]);
    const int left = face_of_halfedge(path[i], path[i + 1]);
    if (right[i] < 0 || left < 0)
      throw ArgumentError("--seam " + text + ": (" + std::to_string(path[i]) + ", " + std::to_string(path[i + 1]) + ") is " +
                          (right[i] < 0 && left < 0 ? "not an edge of the mesh" : "a boundary edge (a seam needs faces on both sides)") +
                          "; give a path of interior control edges");
  }
  int set = 0;
  auto mark = [&](int f, int v) {
    const Color3 c = colour ? *colour : mesh.colors[static_cast<size_t>(v)];
    mesh.corner_colors.corners[{f, v}] = corner_color_entry(mesh, c);
    ++set;
  };
  // Around v from face f (holding u -> v): the faces reached through the
  // halfedges v -> w leaving each face, until `stop` (a face holding v -> stop)
  // or the boundary. Returns false (marking nothing) when the walk comes back
  // to f: v is interior and there is nothing to stop at.
  auto walk = [&](int v, int f, int stop) {
    std::vector<int> faces;
    for (int g = f;;) {
      faces.push_back(g);
      const int c = corner_of(mesh, g, v);
      const int b = mesh.face_offsets[g], e = mesh.face_offsets[g + 1];
      const int w = mesh.face_vertices[c + 1 < e ? c + 1 : b];
      if (w == stop) break;
      g = face_of_halfedge(w, v);
      if (g < 0) break;
      if (g == f) return false;
      if (static_cast<int>(faces.size()) > mesh.num_faces()) return false;
    }
    for (int g : faces) mark(g, v);
    return true;
  };
  walk(path[0], right[0], -1);  // (an interior start is a dart: nothing to split)
  for (int i = 1; i + 1 < n; ++i)
    if (!walk(path[i], right[i], path[i - 1]))
      throw ArgumentError("--seam " + text + ": the path turns back at vertex " + std::to_string(path[i]));
  // The last vertex: from the face holding path[n-1] -> path[n-2], the other way round to the boundary.
  {
    const int v = path[n - 1];
    std::vector<int> faces;
    int g = face_of_halfedge(v, path[n - 2]);
    const int start = g;
    bool interior = false;
    while (g >= 0) {
      faces.push_back(g);
      const int c = corner_of(mesh, g, v);
      const int b = mesh.face_offsets[g], e = mesh.face_offsets[g + 1];
      const int u = mesh.face_vertices[c > b ? c - 1 : e - 1];
      g = face_of_halfedge(v, u);
      if (g == start || static_cast<int>(faces.size()) > mesh.num_faces()) {
        interior = true;
        break;
      }
    }
    if (!interior)
      for (int h : faces) mark(h, v);
  }
  return set;
}

CommandRegistration reg{{
    "edit",
    "Add a multi-resolution edit (move / colour a vertex of any level), or set colour weights, corner sharpness, corner colours or colour seams",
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
      sub.add_option("--corner-color", args->corner_colors,
                     "F,V,#rrggbb: colour of the corner of face F at its vertex V (a colour seam where it differs from "
                     "the neighbouring corners; corners of one vertex with the same colour share it); F,V,vertex "
                     "removes it (repeatable)");
      sub.add_option("--seam", args->seams,
                     "V0,V1,...: a colour seam along this path of control edges: the corners on its right get their "
                     "own colour (--seam-color, else their vertex's: recolour them with --corner-color) (repeatable)");
      sub.add_option("--seam-color", args->seam_color, "#rrggbb: the colour of the right side of each --seam");
      sub.add_option("--fvar-interpolation", args->fvar_interpolation,
                     "how colours are interpolated along seams (OpenSubdiv's face-varying options): none, "
                     "corners_only, corners_plus1 (default), corners_plus2, boundaries, all")
          ->check(one_of({"none", "corners_only", "corners_plus1", "corners_plus2", "boundaries", "all"}));
      sub.add_option("--scheme", args->scheme,
                     "numbering of levels >= 1 for a mesh without edits: ternary (default), binary, catmull-clark")
          ->check(one_of({"ternary", "binary", "catmull-clark"}));
      sub.add_flag("-q,--quiet", args->quiet, "do not print the summary or the progress");
      return [args] {
        const bool vertex_edit = !args->move.empty() || !args->color.empty() || args->clear;
        if (vertex_edit && (!args->level || !args->vertex))
          throw ArgumentError("--move, --color and --clear need --level K and --vertex I");
        if (args->pin && args->color.empty()) throw ArgumentError("--pin needs --color #rrggbb");
        const bool color_seams = !args->corner_colors.empty() || !args->seams.empty() || !args->fvar_interpolation.empty();
        if (!vertex_edit && args->weights.empty() && args->corners.empty() && !corners_option() && !color_seams)
          throw ArgumentError("nothing to do: give --move, --color, --clear, --weight, --corner, --corners, "
                              "--corner-color, --seam or --fvar-interpolation");
        if (!args->seam_color.empty() && args->seams.empty()) throw ArgumentError("--seam-color needs --seam");
        std::optional<Color3> seam_color;
        if (!args->seam_color.empty()) {
          seam_color = parse_hex_color(args->seam_color);
          if (!seam_color) throw ArgumentError("--seam-color: '" + args->seam_color + "' is not a colour (use #rrggbb)");
        }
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
        if (color_seams && out_format != FileFormat::Json)
          throw ArgumentError("-o " + args->output + ": OBJ, PLY and OFF cannot store corner colours (colour seams); "
                              "save as *.gmesh.json");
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
        int seam_corners = 0;
        if (color_seams) {
          for (const auto& [key, e] : file.edits.vertices)
            if (e.has_color())
              throw InputError(args->input + ": its colour edit of level " + std::to_string(key.first) + " vertex " +
                               std::to_string(key.second) + " cannot be combined with corner colours; remove the "
                               "colour edits (surf2d edit --clear) first");
          for (const std::string& t : args->corner_colors) apply_corner_color(file.mesh, t);
          for (const std::string& t : args->seams) seam_corners += apply_seam(file.mesh, t, seam_color);
          if (!args->fvar_interpolation.empty())
            file.mesh.corner_colors.interpolation = *parse_fvar_interpolation(args->fvar_interpolation);
        }
        if (color && file.mesh.has_corner_colors())
          throw ArgumentError("--color: " + args->input + " has corner colours, which colour edits cannot be combined "
                              "with; set the colours of corners instead (--corner-color F,V,#rrggbb)");
        if (!vertex_edit) {
          write_mesh_with_edits(file.mesh, file.edits, args->output, file.page);
          if (!args->quiet) {
            std::cout << args->output << ": ";
            if (!args->weights.empty()) std::cout << args->weights.size() << " weight(s) set";
            if (!corners.empty() || corners_option())
              std::cout << (args->weights.empty() ? "" : ", ") << file.mesh.corners.size()
                        << " corner vertex(es) in the mesh";
            if (color_seams)
              std::cout << (args->weights.empty() && corners.empty() && !corners_option() ? "" : ", ")
                        << file.mesh.corner_colors.corners.size() << " corner colour(s) in the mesh ("
                        << (seam_corners > 0 ? std::to_string(seam_corners) + " set along seams, " : "")
                        << "interpolation " << to_string(file.mesh.corner_colors.interpolation) << ")";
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
        write_mesh_with_edits(eval.control(), eval.edits(), args->output, file.page);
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
