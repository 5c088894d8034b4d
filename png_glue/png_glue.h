#pragma once
// The libpng callbacks the PNG readers of gradmesh/ and photo/ share (see
// png_glue/CMakeLists.txt). Internal: included by .cpp files that link
// libpng themselves; not installed.
//
// libpng reports errors by longjmp: on_error records the message in the
// ErrorState given to png_create_{read,write}_struct and jumps to the
// caller's setjmp frame, whose C++ wrapper turns the message into an
// exception.
#include <png.h>

#include <cstddef>

namespace surf2d::png_glue {

/// Where on_error records libpng's message (the struct's error pointer).
struct ErrorState {
  char message[256] = {0};
};
/// libpng's error callback: records the message, then png_longjmp.
void on_error(png_structp png, png_const_charp msg);
/// libpng's warning callback: warnings are not reported.
void on_warning(png_structp png, png_const_charp msg);

/// A PNG in memory, read through png_set_read_fn(png, &reader, on_read).
struct MemoryReader {
  const unsigned char* data;
  std::size_t size;
  std::size_t pos;
};
/// Reads from the MemoryReader (the struct's io pointer); past its end, a
/// libpng error "unexpected end of file (truncated PNG)".
void on_read(png_structp png, png_bytep out, png_size_t length);

}  // namespace surf2d::png_glue
