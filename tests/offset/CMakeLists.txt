surf2d_test(offset_tests
  SOURCES test_curve.cpp test_drawing.cpp test_check.cpp test_offset.cpp test_robust.cpp test_layout.cpp
  LIBS surf2d_offset)
surf2d_test(offset_property_tests
  SOURCES test_properties.cpp
  LIBS surf2d_offset)
surf2d_test(offset_defaults_tests
  SOURCES test_properties_tight.cpp
  LIBS surf2d_offset)
surf2d_test(offset_scale_tests
  SOURCES test_scale.cpp
  LIBS surf2d_offset surf2d_test_meshes)
surf2d_test(offset_crossings_tests
  SOURCES test_crossings.cpp
  LIBS surf2d_offset)
