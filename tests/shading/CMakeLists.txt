surf2d_test(shading_tests
  SOURCES test_drawing.cpp test_profile.cpp test_locality.cpp test_clipping.cpp test_compose.cpp test_svg_import.cpp
    test_geometry.cpp test_threads.cpp
  LIBS surf2d_shading)
