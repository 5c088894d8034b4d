// Not a test (no assertions): measures the viewer's frame times on a 10k-face
// mesh at the default levels (ternary, 3 levels, limit: ~1.44 M quads).
// Generates a 100 x 100 jittered, coloured quad grid into a temporary file,
// runs surf2d-view under xvfb-run with a script that makes edits at levels 2
// and 0 and prints the "stats" of the frame that applied each edit and of
// idle frames, then prints those lines.
//   surf2d_bench_viewer [--keep DIR] [--no-wireframe]
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>

#include "edits/evaluator.h"
#include "edits/mesh_file.h"
#include "tests/meshes/meshes.h"

namespace fs = std::filesystem;
using namespace surf2d;

int main(int argc, char** argv) {
  fs::path dir = fs::temp_directory_path() / "surf2d_surf2d_bench_viewer";
  bool wire = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--keep" && i + 1 < argc)
      dir = argv[++i];
    else if (a == "--no-wireframe")
      wire = false;
    else {
      std::cerr << "surf2d_bench_viewer: error: unknown argument '" << a << "'\nusage: surf2d_bench_viewer [--keep DIR] [--no-wireframe]\n";
      return 2;
    }
  }
  fs::create_directories(dir);
  const Mesh mesh = test::smooth_grid(100, 1000.0, 7);
  const fs::path file = dir / "grid100.gmesh.json", script = dir / "bench.json", log = dir / "bench.log";
  write_mesh_with_edits(mesh, Edits{}, file);
  RefineOptions o;
  o.levels = 2;
  const EditEvaluator probe(mesh, Edits{}, o);
  const int n1 = probe.topology(1).num_vertices, n2 = probe.topology(2).num_vertices;
  const int v2 = n1 + (n2 - n1) / 2, v0 = 50 * 101 + 50;
  std::ostringstream s;
  auto stats = [&](const std::string& label) {
    s << R"({"action": "stats", "label": ")" << label << R"("},)"
      << "\n";
  };
  s << "["
    << R"({"action": "open", "path": ")" << file.string() << R"("},)"
    << "\n";
  if (!wire)
    s << R"({"action": "show", "wireframe": false},)"
      << "\n";
  s << R"({"action": "wait", "frames": 3},)"
    << "\n";
  stats("idle after open");
  for (int k = 0; k < 3; ++k) stats("idle");
  for (int level : {2, 0}) {
    const int v = level == 2 ? v2 : v0;
    s << R"({"action": "select", "level": )" << level << R"(, "vertex": )" << v << "},\n";
    s << R"({"action": "wait", "frames": 3},)"
      << "\n";
    stats("idle, edit level " + std::to_string(level));
    s << R"({"action": "set_color", "color": "#ff2000"},)"
      << "\n";
    stats("EDIT colour at level " + std::to_string(level));
    stats("idle");
    s << R"({"action": "move", "delta": [3, -2]},)"
      << "\n";
    stats("EDIT move at level " + std::to_string(level));
    stats("idle");
    s << R"({"action": "set_color", "color": "#00ff80", "mode": "pin"},)"
      << "\n";
    stats("EDIT pin at level " + std::to_string(level));
    s << R"({"action": "undo"},)"
      << "\n";
    stats("EDIT undo at level " + std::to_string(level));
    stats("idle");
  }
  s << R"({"action": "quit", "discard": true}])"
    << "\n";
  { std::ofstream(script) << s.str(); }
  const std::string cmd = std::string("timeout 900 ") + SURF2D_XVFB_RUN + " -a -s '-screen 0 1280x1024x24' " +
                          SURF2D_VIEW_EXE + " --script '" + script.string() + "' > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line))
    if (line.find("stats") != std::string::npos || line.find("error") != std::string::npos) std::cout << line << "\n";
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0) std::cerr << "surf2d_bench_viewer: the viewer exited with " << code << " (log: " << log << ")\n";
  return code;
}
