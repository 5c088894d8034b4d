# cornsweet/: Cornsweet surfaces for selective contrast enhancement of
# photographs (dissertation chapter 7): edges and chains, B-spline fitting,
# control meshes by Solution 1 (offset/), NURBS surfaces, the depth image D
# and its application in xyY; the baselines (unsharp mask, Trentacoste et al.,
# fast local Laplacian), measures and scan-line plots. OpenCV stays in .cpp files.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
surf2d_library(cornsweet
  SOURCES
    color.cpp
    edges.cpp
    fit.cpp
    curves.cpp
    textureness.cpp
    surfaces.cpp
    border.cpp
    apply.cpp
    cornsweet.cpp
    baselines.cpp
    measures.cpp
    debug.cpp
    svg_edges.cpp
    edge_image.cpp
    smooth.cpp
  PUBLIC_DEPS surf2d::offset surf2d::distance surf2d::gradmesh surf2d::photo surf2d::svg TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE_DEPS opencv_core opencv_imgproc)
target_include_directories(surf2d_cornsweet SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
