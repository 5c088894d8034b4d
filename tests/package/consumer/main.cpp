// A program outside the surf2d tree: reads a gradient mesh and renders it.
#include <cstdio>

#include "gradmesh/png.h"
#include "gradmesh/render.h"
#include "halfedge/io.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer MESH OUT.png\n");
    return 2;
  }
  const surf2d::Mesh mesh = surf2d::read_mesh(argv[1]);
  surf2d::RenderOptions options;
  options.width = 64;
  surf2d::write_png(surf2d::render(mesh, options), argv[2]);
  return 0;
}
