#include "png_glue/png_glue.h"

#include <cstdio>
#include <cstring>

namespace surf2d::png_glue {

void on_error(png_structp png, png_const_charp msg) {
  auto* state = static_cast<ErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

void on_read(png_structp png, png_bytep out, png_size_t length) {
  auto* r = static_cast<MemoryReader*>(png_get_io_ptr(png));
  if (length > r->size - r->pos) png_error(png, "unexpected end of file (truncated PNG)");
  std::memcpy(out, r->data + r->pos, length);
  r->pos += length;
}

}  // namespace surf2d::png_glue
