# core/: what every module shares, once: the small value types (Vec2, Color3,
# Box2), the error hierarchy and Warnings, atomic file writes and colour
# conversion. The bottom of the dependency graph: it depends on nothing but
# the standard library and TBB.
surf2d_library(core
  SOURCES
    atomic_file.cpp
    color.cpp
  PUBLIC_DEPS TBB::tbb)
