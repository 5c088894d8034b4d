# halfedge/: the plain-data gradient mesh, colour spaces, validation, analysis
# and file I/O. OpenMesh is a private dependency (used in .cpp files and in
# halfedge/detail/ only).
surf2d_library(halfedge
  SOURCES
    colour.cpp
    atomic_file.cpp
    validate.cpp
    analysis.cpp
    detail/polymesh.cpp
    detail/text_scan.cpp
    detail/json_read.cpp
    io.cpp
    io_json.cpp
    io_obj.cpp
    io_ply.cpp
    io_off.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS OpenMeshCore)
