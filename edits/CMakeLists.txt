# edits/: multi-resolution edits (dissertation §6.4) — the edit model, its JSON
# form, mesh files with edits, and the incremental evaluator built on
# subdivide's Refiner.
if(NOT TARGET surf2d_subdivide)
  message(STATUS "edits: skipped (surf2d_subdivide is missing)")
  return()
endif()
surf2d_library(edits
  SOURCES
    edits.cpp
    edits_json.cpp
    mesh_file.cpp
    applied_edits.cpp
    evaluator.cpp
  PUBLIC_DEPS surf2d_subdivide surf2d_halfedge nlohmann_json::nlohmann_json)
