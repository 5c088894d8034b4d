// The OFF reader (halfedge/io_off.cpp): any bytes as a *.off file.
#include "fuzz/mesh_target.h"

SURF2D_FUZZ_TARGET(std::string_view data) { surf2d::fuzz::mesh_reader_target(data, surf2d::FileFormat::Off); }
