// The PLY reader (halfedge/io_ply.cpp), ascii and binary: any bytes as a *.ply file.
#include "fuzz/mesh_target.h"

SURF2D_FUZZ_TARGET(std::string_view data) { surf2d::fuzz::mesh_reader_target(data, surf2d::FileFormat::Ply); }
