surf2d_test(test_halfedge_validate SOURCES test_validate.cpp LIBS surf2d::halfedge surf2d_test_meshes)
surf2d_test(test_halfedge_io SOURCES test_io.cpp LIBS surf2d::halfedge surf2d_test_meshes)
surf2d_test(test_halfedge_analysis SOURCES test_analysis.cpp LIBS surf2d::halfedge surf2d_test_meshes)
surf2d_test(test_halfedge_limits SOURCES test_limits.cpp LIBS surf2d::halfedge)
