# distance/: labelled exact distance transform (dense, TBB), sparse narrow-band
# field (OpenVDB storage), exact Voronoi diagram / medial axis of segments
# (CGAL Segment_Delaunay_graph_2), gradients and particle tracing.
# CGAL and OpenVDB are private and live in separate translation units
# (voronoi.cpp, sparse_field.cpp): never in headers, never together.
find_package(CGAL REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

surf2d_library(distance
  SOURCES
    segment.cpp
    query.cpp
    distance_field.cpp
    sparse_field.cpp
    voronoi.cpp
    trace.cpp
  PUBLIC_DEPS surf2d::core TBB::tbb
  PRIVATE_DEPS CGAL::CGAL OpenVDB::openvdb)

# The EDT's vector and scalar paths promise the same IEEE operations: no
# contraction into FMAs (which GCC's default -ffp-contract=fast would allow
# inside the AVX-512 functions).
set_source_files_properties(distance_field.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
