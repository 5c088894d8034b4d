# gradmesh/: the gradient-mesh primitive (refine with edits + rasterise), the
# N-channel rasteriser, images and PNG.
surf2d_library(gradmesh
  SOURCES
    image.cpp
    png.cpp
    view.cpp
    raster_geometry.cpp
    rasterize.cpp
    rasterize_tiles.cpp
    raster_height.cpp
    folds.cpp
    render.cpp
  PUBLIC_DEPS surf2d::edits surf2d::subdivide surf2d::halfedge TBB::tbb
  PRIVATE_DEPS surf2d::png_glue PNG::PNG ${LIBDEFLATE_LIBRARY})
target_include_directories(surf2d_gradmesh PRIVATE ${LIBDEFLATE_INCLUDE_DIR})
