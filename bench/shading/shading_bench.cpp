// surf2d_bench_shading: frames of shading drawings (first version: timing of
// full and attribute-edit frames of one drawing).
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "shading/scene.h"
#include "shading/svg_import.h"

using namespace surf2d;

int main(int argc, char** argv) {
  std::string file;
  int repeat = 5, threads = 2, width = 800;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--width" && i + 1 < argc) width = std::atoi(argv[++i]);
    else file = a;
  }
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  shading::ShadingDrawing d;
  if (file.size() > 4 && file.substr(file.size() - 4) == ".svg") {
    Warnings w;
    d = shading::read_svg_drawing(file, {}, w);
  } else {
    d = shading::read_drawing(file);
  }
  const Box2 b = shading::default_view_box(d);
  const View view{b.x0, b.y0, b.x1, b.y1};
  const int height = static_cast<int>(width * (b.y1 - b.y0) / (b.x1 - b.x0));
  shading::Scene scene(d);
  scene.set_view(view, width, height);
  for (int r = 0; r < repeat; ++r) {
    scene.invalidate();
    scene.render();
    const auto& s = scene.stats();
    std::printf("full: mesh %.2f flat %.2f surf %.2f sums %.2f comp %.2f total %.2f ms (%d surfaces)\n", s.mesh_ms,
                s.flat_ms, s.surface_ms, s.raster_ms, s.composite_ms, s.total_ms, s.surfaces_total);
  }
  return 0;
}
