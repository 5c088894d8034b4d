# core/: what every module shares, once: the small value types (Vec2, Color3,
# Box2), the error hierarchy and Warnings, atomic file writes, colour
# conversion (double, the rasteriser's float path and the viewer's GLSL, all
# from color_constants.h), planar geometry, the face triangulation, the
# parallel-loop helper and the one JSON parser every JSON reader uses
# (json_read.h). The bottom of the dependency graph: it depends on nothing but
# the standard library, TBB and nlohmann-json (header-only).
surf2d_library(core
  SOURCES
    atomic_file.cpp
    color.cpp
    color_glsl.cpp
    file_kind.cpp
    format.cpp
    geometry.cpp
    huge_pages.cpp
    json_read.cpp
    memory_limit.cpp
    progress.cpp
    srgb_encoder.cpp
  PUBLIC_DEPS TBB::tbb nlohmann_json::nlohmann_json)
