// A program outside the surf2d tree: reads a gradient mesh and renders it.
#include <cstdio>

#include "core/errors.h"
#include "gradmesh/png.h"
#include "gradmesh/render.h"
#include "halfedge/io.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer MESH OUT.png\n");
    return 2;
  }
  try {
    const surf2d::Mesh mesh = surf2d::read_mesh(argv[1]);
    surf2d::RenderOptions options;
    options.width = 64;
    surf2d::write_png(surf2d::render(mesh, options), argv[2]);
  } catch (const surf2d::Error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
