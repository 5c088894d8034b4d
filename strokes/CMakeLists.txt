# strokes/: stroke-driven artistic image processing (dissertation chapter 8):
# stroke sets (SVG or colour-coded pictures) with edge, barrier and texture
# strokes; edge strokes thinned, snapped to the image edge and split at
# junctions; the Cornsweet pipeline of cornsweet/ driven by them, in the
# luminance, grey, rgb, chroma or saturation channel. OpenCV stays in .cpp files.
find_package(OpenCV REQUIRED COMPONENTS core imgproc photo xphoto)
surf2d_library(strokes
  SOURCES
    stroke_set.cpp
    edge_strokes.cpp
    channels.cpp
    strokes.cpp
    incremental.cpp
    incremental_stages.cpp
    filters.cpp
    debug.cpp
    intrinsic.cpp
    shade_photo.cpp
    shading_curves.cpp
  PUBLIC_DEPS surf2d::cornsweet surf2d::shading surf2d::photo surf2d::svg TBB::tbb
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_photo opencv_xphoto)
target_include_directories(surf2d_strokes SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
