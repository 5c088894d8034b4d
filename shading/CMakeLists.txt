# shading/: shading curves (dissertation chapter 5): drawings with layers and
# flat-colour regions, Catmull-Clark surfaces of the control meshes of
# offset/, their heights rendered with the rasteriser, composition in CIELAB
# or RGB, blend modes, clipping avoidance, and SVG input through svg/.
# Cairo (region fills, regions.cpp) and OpenEXR (image_io.cpp) are private.
find_package(PkgConfig REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
surf2d_library(shading
  SOURCES
    drawing.cpp
    validate.cpp
    curve_geometry.cpp
    regions.cpp
    surface.cpp
    raster.cpp
    compose.cpp
    scene.cpp
    scene_compose.cpp
    image_io.cpp
    fit.cpp
    svg_import.cpp
  PUBLIC_DEPS surf2d::offset surf2d::gradmesh surf2d::subdivide surf2d::svg TBB::tbb
  PRIVATE_DEPS PkgConfig::CAIRO OpenEXR::OpenEXR Eigen3::Eigen)
