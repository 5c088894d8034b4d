surf2d_test(cornsweet_tests
  SOURCES test_edges.cpp test_fit.cpp test_surfaces.cpp test_color.cpp test_baselines.cpp test_pipeline.cpp test_border.cpp
  LIBS surf2d_cornsweet)
target_include_directories(cornsweet_tests PRIVATE ${PROJECT_SOURCE_DIR})

if(TARGET surf2d)
  surf2d_test(cornsweet_cli_tests
    SOURCES cli_test.cpp
    LIBS surf2d_photo)
  target_include_directories(cornsweet_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(cornsweet_cli_tests PRIVATE SURF2D_EXE="$<TARGET_FILE:surf2d>")
  add_dependencies(cornsweet_cli_tests surf2d)
endif()
