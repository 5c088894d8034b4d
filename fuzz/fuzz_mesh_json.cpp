// The native JSON mesh reader of halfedge/ (io_json.cpp), without edits:
// any bytes as a *.gmesh.json file.
#include "fuzz/mesh_target.h"

SURF2D_FUZZ_TARGET(std::string_view data) { surf2d::fuzz::mesh_reader_target(data, surf2d::FileFormat::Json); }
