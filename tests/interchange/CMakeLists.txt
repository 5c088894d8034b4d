find_package(ZLIB REQUIRED)
surf2d_test(interchange_tests
  SOURCES test_vector.cpp
  LIBS surf2d::interchange surf2d::subdivide surf2d::halfedge ZLIB::ZLIB)
