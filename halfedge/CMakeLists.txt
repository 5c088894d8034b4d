# halfedge/: the plain-data gradient mesh, validation, analysis and file I/O,
# on core/. OpenMesh is a private dependency (used in .cpp files and in
# halfedge/detail/ only).
surf2d_library(halfedge
  SOURCES
    validate.cpp
    analysis.cpp
    corners.cpp
    corner_colors.cpp
    detail/polymesh.cpp
    detail/text_scan.cpp
    io.cpp
    io_json.cpp
    io_obj.cpp
    io_ply.cpp
    io_off.cpp
  PUBLIC_DEPS surf2d::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS OpenMeshCore)
