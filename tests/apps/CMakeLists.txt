# tests/apps/: the `surf2d` command line (exit codes, diagnostics, outputs),
# golden images of a few examples, and properties of every example's render.
# The tests run the built binary, whose path is a compile definition.
if(NOT TARGET surf2d OR NOT TARGET surf2d_gradmesh)
  message(STATUS "tests/apps: skipped (the surf2d tool or surf2d_gradmesh is missing)")
  return()
endif()

surf2d_test(surf2d_apps_tests
  SOURCES cli_test.cpp edits_cli_test.cpp offset_cli_test.cpp golden_test.cpp examples_test.cpp robust_cli_test.cpp dataloss_test.cpp memory_test.cpp seams_test.cpp
    shade_cli_test.cpp corners_cli_test.cpp
  LIBS surf2d_gradmesh surf2d_subdivide surf2d_halfedge surf2d_offset)
target_include_directories(surf2d_apps_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(surf2d_apps_tests PRIVATE SURF2D_EXE="$<TARGET_FILE:surf2d>")
add_dependencies(surf2d_apps_tests surf2d)
if(TARGET surf2d-view)  # `surf2d view` runs it (found next to surf2d in the build tree)
  target_compile_definitions(surf2d_apps_tests PRIVATE SURF2D_HAVE_VIEWER=1)
  add_dependencies(surf2d_apps_tests surf2d-view)
endif()
surf2d_test(fvar_cli_tests
  SOURCES fvar_cli_test.cpp
  LIBS surf2d_gradmesh surf2d_subdivide surf2d_halfedge)
target_include_directories(fvar_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fvar_cli_tests PRIVATE SURF2D_EXE="$<TARGET_FILE:surf2d>")
add_dependencies(fvar_cli_tests surf2d)
