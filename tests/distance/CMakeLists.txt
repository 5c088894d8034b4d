surf2d_test(distance_field_test SOURCES distance_field_test.cpp LIBS surf2d::distance)
surf2d_test(distance_voronoi_test SOURCES voronoi_test.cpp LIBS surf2d::distance)
surf2d_test(distance_sparse_field_test SOURCES sparse_field_test.cpp LIBS surf2d::distance)
surf2d_test(distance_trace_test SOURCES trace_test.cpp LIBS surf2d::distance)
