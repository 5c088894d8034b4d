# core/: what every module shares, once: the small value types (Vec2, Color3,
# Box2), the error hierarchy and Warnings, atomic file writes, colour
# conversion and the one JSON parser every JSON reader uses (json_read.h).
# The bottom of the dependency graph: it depends on nothing but the standard
# library, TBB and nlohmann-json (header-only).
surf2d_library(core
  SOURCES
    atomic_file.cpp
    color.cpp
    file_kind.cpp
    progress.cpp
    json_read.cpp
  PUBLIC_DEPS TBB::tbb nlohmann_json::nlohmann_json)
