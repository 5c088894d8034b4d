# interchange/: gradient meshes in and out of other tools' formats — the limit
# surface as tensor-product patches (PDF, PostScript/EPS, SVG 2 mesh
# gradients), and the research tools' mesh dialects (docs/interchange.md).
# libdeflate (Debian libdeflate-dev) compresses the patch streams; linked by
# name so that the exported package needs no imported target for it.
find_path(SURF2D_LIBDEFLATE_INCLUDE libdeflate.h REQUIRED)
find_library(SURF2D_LIBDEFLATE deflate REQUIRED)
# Cairo (libcairo2-dev): the reference mesh-pattern writer (cairo_export.h),
# linked by name for the same reason.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SURF2D_CAIRO REQUIRED cairo)

surf2d_library(interchange
  SOURCES
    colour_difference.cpp
    vector_surface.cpp
    vector_patch_level.cpp
    vector_adaptive.cpp
    vector_chords.cpp
    vector_colour_errors.cpp
    vector_skirt.cpp
    patch_stream.cpp
    vector_export.cpp
    cairo_export.cpp
    svg_export.cpp
    svg_import.cpp
    svg_import_fit.cpp
    bicubic_slopes.cpp
    lieng_off.cpp
    fash_obj.cpp
    layers.cpp
  PUBLIC_DEPS surf2d::svg surf2d::edits surf2d::gradmesh surf2d::subdivide surf2d::halfedge
  PRIVATE_DEPS TBB::tbb deflate cairo)
target_include_directories(surf2d_interchange PRIVATE ${SURF2D_LIBDEFLATE_INCLUDE} ${SURF2D_CAIRO_INCLUDE_DIRS})
