find_package(PkgConfig REQUIRED)
pkg_check_modules(EXIV2_TEST REQUIRED IMPORTED_TARGET exiv2)
surf2d_test(photo_tests
  SOURCES test_photo_io.cpp
  LIBS surf2d_photo PkgConfig::EXIV2_TEST)
