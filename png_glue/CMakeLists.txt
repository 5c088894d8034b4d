# png_glue/: the libpng glue the two PNG readers share (gradmesh/png.cpp, the
# renders' PNGs; photo/png_codec.cpp, photographs): libpng's error callback
# recording the message for the C++ wrappers, warnings ignored, and reading a
# PNG from memory. A library of its own because core/ is the standard library
# and TBB only and neither gradmesh/ nor photo/ depends on the other. Its
# header includes <png.h> and is for those .cpp files only (not installed).
surf2d_library(png_glue NO_HEADERS
  SOURCES png_glue.cpp
  PRIVATE_DEPS PNG::PNG)
