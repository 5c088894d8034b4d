# svg/: reading SVG 1.1 / 2 documents into cubic Bézier shapes in user units
# (paths, basic shapes, transforms, viewports, <use>, CSS styles, colours),
# with the value parsers (path data, transforms, colours, lengths) public for
# readers of other SVG content (mesh gradients). pugixml is private (xml.cpp).
find_package(pugixml REQUIRED)
surf2d_library(svg
  SOURCES
    transform.cpp
    color.cpp
    length.cpp
    path.cpp
    css.cpp
    xml.cpp
    style.cpp
    document.cpp
  PUBLIC_DEPS surf2d::core
  PRIVATE_DEPS pugixml::pugixml)
