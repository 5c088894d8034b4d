find_package(ZLIB REQUIRED)
surf2d_test(interchange_tests
  SOURCES test_vector.cpp
  LIBS surf2d::interchange surf2d::subdivide surf2d::halfedge ZLIB::ZLIB)
# Renders every export with poppler, MuPDF and Ghostscript (scripts/install-deps.sh).
surf2d_test(interchange_client_tests
  SOURCES test_clients.cpp
  LIBS surf2d::interchange surf2d::gradmesh surf2d::edits)
# The importers: SVG mesh gradients, the research tools' dialects, layers.
surf2d_test(interchange_import_tests
  SOURCES test_import.cpp
  LIBS surf2d::interchange surf2d::svg surf2d::gradmesh surf2d::edits)
