# photo/: photographs in and out — PNG (libpng), JPEG (libjpeg-turbo) and TIFF
# (libtiff) for the pixels and ICC profiles, Exiv2 for EXIF / XMP / IPTC; 8-
# and 16-bit, grey and RGB, alpha kept, EXIF orientation applied on request.
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EXIV2 REQUIRED IMPORTED_TARGET exiv2)
surf2d_library(photo
  SOURCES
    photo.cpp
    io.cpp
    png_codec.cpp
    jpeg_codec.cpp
    tiff_codec.cpp
    metadata.cpp
  PUBLIC_DEPS surf2d::core
  PRIVATE_DEPS surf2d::png_glue PNG::PNG JPEG::JPEG TIFF::TIFF PkgConfig::EXIV2)
