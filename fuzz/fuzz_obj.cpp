// The OBJ reader (halfedge/io_obj.cpp): any bytes as a *.obj file.
#include "fuzz/mesh_target.h"

SURF2D_FUZZ_TARGET(std::string_view data) { surf2d::fuzz::mesh_reader_target(data, surf2d::FileFormat::Obj); }
