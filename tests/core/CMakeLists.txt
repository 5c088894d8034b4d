surf2d_test(test_core_color SOURCES test_color.cpp LIBS surf2d::core)
surf2d_test(test_core_atomic_file SOURCES test_atomic_file.cpp LIBS surf2d::core)
surf2d_test(test_core_atomic_links SOURCES test_atomic_links.cpp LIBS surf2d::core)
