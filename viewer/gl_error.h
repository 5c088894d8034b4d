#pragma once
// The viewer's failures of the window system and OpenGL: no display, no
// OpenGL 3.3 core context, a shader that does not compile or link, an
// incomplete framebuffer, the GPU out of memory. The message says what
// failed and, where GL gives one, its log.
#include "core/errors.h"

namespace surf2d::viewer {

class GlError : public Error {
 public:
  using Error::Error;
};

}  // namespace surf2d::viewer
