surf2d_test(svg_tests
  SOURCES test_path.cpp test_transform.cpp test_color.cpp test_document.cpp test_files.cpp
  LIBS surf2d_svg)
