# offset/: control meshes from curves (dissertation chapter 4): B-spline
# curves with attributes, the JSON drawing format, Solutions 1 and 2 on top of
# distance/, the special cases of §4.2.5, and the Condition 1/2 checker.
surf2d_library(offset
  SOURCES
    curve.cpp
    geometry.cpp
    drawing.cpp
    drawing_json.cpp
    drawing_validate.cpp
    control_mesh.cpp
    control_mesh_read.cpp
    check.cpp
    columns.cpp
    solution1.cpp
    solution1_crossings.cpp
    solution2.cpp
    offset.cpp
    svg.cpp
  PUBLIC_DEPS surf2d::halfedge surf2d::distance nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE_DEPS surf2d::svg)
