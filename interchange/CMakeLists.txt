# interchange/: gradient meshes in and out of other tools' formats — the limit
# surface as tensor-product patches (PDF, PostScript/EPS, SVG 2 mesh
# gradients), and the research tools' mesh dialects (docs/interchange.md).
find_package(ZLIB REQUIRED)

surf2d_library(interchange
  SOURCES
    colour_difference.cpp
    vector_surface.cpp
    patch_stream.cpp
    vector_export.cpp
  PUBLIC_DEPS surf2d::edits surf2d::gradmesh surf2d::subdivide surf2d::halfedge
  PRIVATE_DEPS TBB::tbb ZLIB::ZLIB)
