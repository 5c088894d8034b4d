surf2d_test(gradmesh_tests
  SOURCES test_view.cpp test_rasterize.cpp test_raster_channels.cpp test_png.cpp test_png_limits.cpp test_folds.cpp test_render.cpp test_adaptive.cpp test_adaptive_budget.cpp test_raster_reference.cpp test_render_png.cpp test_raster_window.cpp test_raster_seams.cpp
  LIBS surf2d::gradmesh PNG::PNG surf2d_test_meshes)
surf2d_test(fvar_tests
  SOURCES test_fvar.cpp
  LIBS surf2d::gradmesh surf2d_test_meshes)
surf2d_test(raster_height_tests
  SOURCES test_raster_height.cpp
  LIBS surf2d::gradmesh surf2d_test_meshes)
