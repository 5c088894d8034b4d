surf2d_test(strokes_tests
  SOURCES test_strokes.cpp test_intrinsic.cpp test_shade_photo.cpp test_local_updates.cpp
  LIBS surf2d_strokes)
target_include_directories(strokes_tests PRIVATE ${PROJECT_SOURCE_DIR})

if(TARGET surf2d)
  surf2d_test(strokes_cli_tests
    SOURCES cli_test.cpp
    LIBS surf2d_strokes surf2d_photo)
  target_include_directories(strokes_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(strokes_cli_tests PRIVATE SURF2D_EXE="$<TARGET_FILE:surf2d>")
  add_dependencies(strokes_cli_tests surf2d)
endif()
