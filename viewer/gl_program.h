#pragma once
// OpenGL helpers of the viewer: compiling and linking GLSL programs (the
// shaders are viewer/shaders/*.glsl, embedded at build time), uniforms,
// reading pixels back, and the checks that turn GL failures into GlError.
// Needs a current OpenGL 3.3 core context.
#include <string>

#include "core/types.h"
#include "gradmesh/image.h"
#include "gradmesh/view.h"

namespace surf2d::viewer {

/// Compiles a vertex and a fragment shader and links them into a program.
/// Throws GlError naming `name` and the stage, with GL's info log, when a
/// stage does not compile or the program does not link.
unsigned link_program(const std::string& name, const char* vertex_source, const char* fragment_source);

/// Sets the program's `u_view` uniform to `view` relative to `origin` (the
/// program must be in use).
void set_view_uniform(unsigned program, const View& view, Vec2 origin);

/// Throws GlError ("viewer: OpenGL failed while WHAT: GL_OUT_OF_MEMORY")
/// when OpenGL reports an error since the last check (every error is read,
/// the first one named).
void check_gl(const char* what);
/// Reads and forgets the pending GL errors (others' calls, e.g. the UI's),
/// so that the next check_gl() speaks of what follows.
void discard_gl_errors();

/// The bound read framebuffer's width x height pixels as an Image (8-bit
/// RGBA; rows from the top), alpha 1 where `opaque`.
Image read_rgba8(int width, int height, bool opaque);

/// Throws GlError ("viewer: cannot create WHAT: ...") unless the bound
/// framebuffer is complete.
void check_framebuffer(const std::string& what);

}  // namespace surf2d::viewer
