#include "cornsweet/edge_image.h"

#include "core/errors.h"
#include "photo/io.h"

namespace surf2d::cornsweet {

Mask edge_mask_from_photo(const photo::Photo& e, int w, int h, const std::string& source) {
  if (e.width != w || e.height != h)
    throw InputError(source + ": the edge image is " + std::to_string(e.width) + " x " + std::to_string(e.height) +
                     ", the photo " + std::to_string(w) + " x " + std::to_string(h) +
                     " (after EXIF orientation); they must match: draw the edges on a copy of the photo");
  Mask m(w, h);
  std::size_t bright = 0;
  const int cc = e.colour_channels();
  for (std::size_t i = 0; i < m.v.size(); ++i) {
    double v = 0;
    for (int c = 0; c < cc; ++c) v += e.samples[i * e.channels + c];
    m.v[i] = v / cc > 0.5;
    bright += m.v[i];
  }
  if (bright * 2 > m.v.size()) {
    for (auto& b : m.v) b = !b;
    bright = m.v.size() - bright;
  }
  if (bright == 0)
    throw InputError(source + ": the edge image has no edge pixels (it is one flat colour); draw the edges in white "
                     "on black or in black on white, or use --edges auto");
  return m;
}

Mask read_edge_image(const std::filesystem::path& path, int w, int h, double max_pixels) {
  photo::ReadOptions ro;
  ro.max_pixels = max_pixels;
  ro.bytes_per_pixel = 20;
  photo::Photo e = photo::read_photo(path, ro);
  photo::apply_orientation(e);
  return edge_mask_from_photo(e, w, h, path.string());
}

}  // namespace surf2d::cornsweet
