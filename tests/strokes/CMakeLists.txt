surf2d_test(strokes_tests
  SOURCES test_strokes.cpp
  LIBS surf2d_strokes)
target_include_directories(strokes_tests PRIVATE ${PROJECT_SOURCE_DIR})
