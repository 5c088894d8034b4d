find_package(ZLIB REQUIRED)
surf2d_test(interchange_tests
  SOURCES test_vector.cpp test_vector_adaptive.cpp
  LIBS surf2d::interchange surf2d::subdivide surf2d::halfedge ZLIB::ZLIB surf2d_test_meshes)
# Renders every export with poppler, MuPDF and Ghostscript (scripts/install-deps.sh).
surf2d_test(interchange_client_tests
  SOURCES test_clients.cpp test_clients_adaptive.cpp
  LIBS surf2d::interchange surf2d::gradmesh surf2d::edits)
# The importers: SVG mesh gradients, the research tools' dialects, layers.
surf2d_test(interchange_import_tests
  SOURCES test_import.cpp
  LIBS surf2d::interchange surf2d::svg surf2d::gradmesh surf2d::edits surf2d_test_meshes)
# The command line: file kinds, standard input, letterboxed pages, progress.
if(TARGET surf2d)
  surf2d_test(interchange_cli_tests
    SOURCES test_cli.cpp
    LIBS surf2d::gradmesh)
  target_include_directories(interchange_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(interchange_cli_tests PRIVATE SURF2D_EXE="$<TARGET_FILE:surf2d>")
  add_dependencies(interchange_cli_tests surf2d)
endif()
# Colour seams (corner colours) in the vector export.
surf2d_test(interchange_fvar_tests
  SOURCES test_fvar_export.cpp
  LIBS surf2d::interchange surf2d::subdivide surf2d::halfedge)
