// surf2d montage OUT.png IN.png... : a contact sheet of images in a grid, each
// tile labelled with its file name (without extension). A hidden helper
// subcommand used by scripts/demo.sh for out/gallery.png; Cairo draws it.
// surf2d-modules: gradmesh cairo
#include <CLI/CLI.hpp>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>

#include "apps/command.h"
#include "apps/validators.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "gradmesh/image.h"
#include "gradmesh/png.h"

namespace surf2d::app {
namespace {

struct Args {
  std::string output;
  std::vector<std::string> inputs;
  int columns = 0;
  int tile = 256;
  int gap = 12;
  bool labels = true;
};

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

SurfacePtr make_surface(int w, int h) {
  SurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h), cairo_surface_destroy);
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw IoError("montage: cannot create a " + std::to_string(w) + "x" + std::to_string(h) + " canvas");
  return s;
}

/// Image (straight alpha, floats) -> Cairo ARGB32 (premultiplied, native-endian words).
SurfacePtr to_surface(const Image& image) {
  SurfacePtr s = make_surface(image.width, image.height);
  cairo_surface_flush(s.get());
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  for (int r = 0; r < image.height; ++r) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<size_t>(r) * stride);
    for (int c = 0; c < image.width; ++c) {
      const float* p = image.pixel(c, r);
      const float a = std::clamp(p[3], 0.0f, 1.0f);
      auto ch = [&](float v) { return static_cast<std::uint32_t>(to_u8(std::clamp(v, 0.0f, 1.0f) * a)); };
      row[c] = (static_cast<std::uint32_t>(to_u8(a)) << 24) | (ch(p[0]) << 16) | (ch(p[1]) << 8) | ch(p[2]);
    }
  }
  cairo_surface_mark_dirty(s.get());
  return s;
}

Image from_surface(cairo_surface_t* s) {
  cairo_surface_flush(s);
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  Image image(w, h);
  for (int r = 0; r < h; ++r) {
    auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<size_t>(r) * stride);
    for (int c = 0; c < w; ++c) {
      const std::uint32_t v = row[c];
      const float a = ((v >> 24) & 255) / 255.0f;
      float* p = image.pixel(c, r);
      for (int k = 0; k < 3; ++k) {
        const float premul = ((v >> (16 - 8 * k)) & 255) / 255.0f;
        p[k] = a > 0 ? std::min(1.0f, premul / a) : 0.0f;
      }
      p[3] = a;
    }
  }
  return image;
}

CommandRegistration reg{{
    "montage",
    "",
    [](CLI::App& sub) -> std::function<int()> {
      sub.group("");  // hidden from `surf2d --help`
      sub.description("Lay out PNG images in a labelled grid (a contact sheet)");
      auto args = std::make_shared<Args>();
      sub.add_option("output", args->output, "contact sheet (*.png)")->required();
      sub.add_option("inputs", args->inputs, "images (*.png)")->required();
      sub.add_option("--columns", args->columns, "tiles per row (default: about square)")->check(integer_range(0, 100));
      sub.add_option("--tile", args->tile, "tile size in pixels (images are scaled to fit)")
          ->check(integer_range(16, 4096))
          ->capture_default_str();
      sub.add_flag("!--no-labels", args->labels, "do not write the file names under the tiles");
      return [args] {
        const int n = static_cast<int>(args->inputs.size());
        const int cols = args->columns > 0 ? std::min(args->columns, n)
                                           : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
        const int rows = (n + cols - 1) / cols;
        const int label_h = args->labels ? 24 : 0;
        const int cell_w = args->tile + args->gap, cell_h = args->tile + label_h + args->gap;
        const int width = cols * cell_w + args->gap, height = rows * cell_h + args->gap;
        {
          // The canvas (cairo's 4 bytes a pixel, then the float image and the
          // encoder's rows) and the largest input (samples, floats, a cairo copy),
          // its size read from the PNG header before decoding.
          double largest = 0;
          for (const std::string& in : args->inputs) {
            std::ifstream f(in, std::ios::binary);
            unsigned char h[24] = {};
            if (f.read(reinterpret_cast<char*>(h), sizeof h) && h[1] == 'P' && h[2] == 'N' && h[3] == 'G') {
              const double w = (double(h[16]) * 16777216 + h[17] * 65536 + h[18] * 256 + h[19]);
              const double hh = (double(h[20]) * 16777216 + h[21] * 65536 + h[22] * 256 + h[23]);
              largest = std::max(largest, w * hh);
            }
          }
          MemoryEstimate e;
          e.add("the program", baseline_bytes());
          e.add("the " + std::to_string(width) + "x" + std::to_string(height) + " sheet",
                static_cast<double>(width) * height * (4 + 16 + 8));
          e.add("the largest image", largest * (8 + 16 + 4));
          guard_memory(e, "laying out");
        }
        SurfacePtr canvas = make_surface(width, height);
        ContextPtr cr(cairo_create(canvas.get()), cairo_destroy);
        cairo_set_source_rgb(cr.get(), 0.93, 0.93, 0.92);
        cairo_paint(cr.get());
        for (int i = 0; i < n; ++i) {
          const Image image = read_png(args->inputs[i]);
          const int x = args->gap + (i % cols) * cell_w, y = args->gap + (i / cols) * cell_h;
          // A white tile behind each image shows where the render is transparent.
          cairo_set_source_rgb(cr.get(), 1, 1, 1);
          cairo_rectangle(cr.get(), x, y, args->tile, args->tile);
          cairo_fill(cr.get());
          SurfacePtr pic = to_surface(image);
          const double scale = std::min(static_cast<double>(args->tile) / image.width,
                                        static_cast<double>(args->tile) / image.height);
          cairo_save(cr.get());
          cairo_translate(cr.get(), x + (args->tile - scale * image.width) / 2,
                          y + (args->tile - scale * image.height) / 2);
          cairo_scale(cr.get(), scale, scale);
          cairo_set_source_surface(cr.get(), pic.get(), 0, 0);
          cairo_pattern_set_filter(cairo_get_source(cr.get()), CAIRO_FILTER_GOOD);
          cairo_paint(cr.get());
          cairo_restore(cr.get());
          if (args->labels) {
            std::string name = std::filesystem::path(args->inputs[i]).filename().string();
            if (auto dot = name.find('.'); dot != std::string::npos) name.resize(dot);
            cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
            cairo_set_font_size(cr.get(), 15);
            cairo_text_extents_t ext;
            cairo_text_extents(cr.get(), name.c_str(), &ext);
            cairo_set_source_rgb(cr.get(), 0.15, 0.15, 0.15);
            cairo_move_to(cr.get(), x + (args->tile - ext.width) / 2 - ext.x_bearing, y + args->tile + 18);
            cairo_show_text(cr.get(), name.c_str());
          }
        }
        write_png(from_surface(canvas.get()), args->output);
        return 0;
      };
    },
    "combine fewer or smaller images"}};

}  // namespace
}  // namespace surf2d::app
