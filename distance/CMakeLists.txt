# distance/: labelled exact distance transform (dense, TBB), sparse narrow-band
# field (OpenVDB storage), exact Voronoi diagram / medial axis of segments
# (CGAL Segment_Delaunay_graph_2), gradients and particle tracing.
# CGAL and OpenVDB are private and live in separate translation units
# (voronoi.cpp, sparse_field.cpp): never in headers, never together; the
# diagram's queries (voronoi_queries.cpp) work on CGAL-free arrays.
# The sparse field is a library of its own, surf2d::distance_sparse, so that
# only its users load OpenVDB: linked into every process, its 69k relocations
# were a tenth of a second of start-up CPU for each `surf2d` command.
find_package(CGAL REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

surf2d_library(distance
  SOURCES
    segment.cpp
    query.cpp
    distance_field.cpp
    edt_bands.cpp
    edt_dispatch.cpp
    edt_scalar.cpp
    edt_avx2.cpp
    edt_avx512.cpp
    voronoi.cpp
    voronoi_edges.cpp
    voronoi_queries.cpp
    trace.cpp
  PUBLIC_DEPS surf2d::core TBB::tbb
  PRIVATE_DEPS CGAL::CGAL)
# (its header, distance/sparse_field.h, is installed with distance's)
surf2d_library(distance_sparse NO_HEADERS
  SOURCES sparse_field.cpp
  PUBLIC_DEPS surf2d::distance
  PRIVATE_DEPS OpenVDB::openvdb)

# The EDT (detail/edt.h): the public entry points, the banded algorithm, the
# dispatch and one file per kernel path. Its vector and scalar paths promise
# the same IEEE operations: no contraction into FMAs (which GCC's default
# -ffp-contract=fast would allow inside the AVX-512 functions), in every EDT
# file, since the inline helpers of detail/edt.h are compiled in each.
# The ISA files need no -m flags: each vector kernel carries its own
# __attribute__((target(...))), so the files build on any x86-64 compiler
# and nothing else in them (inline helpers, std:: templates the linker could
# keep for the whole library) is compiled for AVX2 / AVX-512.
set_source_files_properties(distance_field.cpp edt_bands.cpp edt_dispatch.cpp edt_scalar.cpp edt_avx2.cpp
  edt_avx512.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

# OpenVDB's trees use oneTBB's concurrent_hash_map, whose tagged bucket
# pointers UBSan reports (cmake/sanitize-ignorelist.txt).
if(SURF2D_SANITIZE_IGNORELIST_FLAG)
  set_source_files_properties(sparse_field.cpp PROPERTIES COMPILE_OPTIONS "${SURF2D_SANITIZE_IGNORELIST_FLAG}")
endif()
