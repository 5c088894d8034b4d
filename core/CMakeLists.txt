# core/: what every module shares, once: the small value types (Vec2, Color3,
# Box2), the error hierarchy and Warnings, atomic file writes, colour
# conversion (double, the rasteriser's float path and the viewer's GLSL, all
# from color_constants.h), planar geometry, the face triangulation and the
# parallel-loop helper. The bottom of the dependency graph: it depends on
# nothing but the standard library and TBB.
surf2d_library(core
  SOURCES
    atomic_file.cpp
    color.cpp
    color_glsl.cpp
    format.cpp
    geometry.cpp
    srgb_encoder.cpp
  PUBLIC_DEPS TBB::tbb)
