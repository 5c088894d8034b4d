surf2d_test(subdivide_tests
  SOURCES test_rules.cpp test_corners.cpp test_refine.cpp test_properties.cpp test_local.cpp test_primvar.cpp test_scale.cpp test_golden_levels.cpp test_patches.cpp test_quad_split.cpp test_large_faces.cpp
  LIBS surf2d::subdivide surf2d::halfedge surf2d_test_meshes)
