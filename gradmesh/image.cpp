#include "gradmesh/image.h"

#include <cmath>
#include <string>

#include "core/errors.h"
#include "core/huge_pages.h"
#include "core/parallel.h"

namespace surf2d {

Image::Image(int w, int h) : Image(w, h, 1) {}

Image::Image(int w, int h, int threads) : Image(uninitialized(w, h, threads)) {
  std::fill(pixels.begin(), pixels.end(), 0.0f);
}

Image Image::uninitialized(int w, int h, int threads) {
  if (w < 0 || h < 0)
    throw ArgumentError("Image: negative size " + std::to_string(w) + " x " + std::to_string(h));
  check_threads(threads, "Image");
  Image img;
  img.width = w, img.height = h;
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h) * 4;
  img.pixels.reserve(n);  // (allocated with the huge-page hint, not yet touched)
  if (threads != 1) prefault_pages(img.pixels.data(), n * sizeof(float), threads);
  img.pixels.resize(n);  // (default-initialised: nothing written)
  return img;
}

std::uint8_t to_u8(float v) {
  if (!(v > 0.0f)) return 0;  // also NaN
  if (v >= 1.0f) return 255;
  return static_cast<std::uint8_t>(std::lround(v * 255.0f));
}

std::uint16_t to_u16(float v) {
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return 65535;
  return static_cast<std::uint16_t>(std::lround(static_cast<double>(v) * 65535.0));
}

std::vector<std::uint8_t> to_rgba8(const Image& image) {
  std::vector<std::uint8_t> out(image.pixels.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = to_u8(image.pixels[i]);
  return out;
}

std::vector<std::uint16_t> to_rgba16(const Image& image) {
  std::vector<std::uint16_t> out(image.pixels.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = to_u16(image.pixels[i]);
  return out;
}

namespace {
void check_count(int width, int height, size_t n, const char* what) {
  if (width < 0 || height < 0 || n != static_cast<size_t>(width) * static_cast<size_t>(height) * 4)
    throw ArgumentError(std::string(what) + ": " + std::to_string(n) + " samples do not make a " +
                        std::to_string(width) + " x " + std::to_string(height) + " RGBA image");
}
}  // namespace

Image from_rgba8(int width, int height, const std::vector<std::uint8_t>& samples) {
  check_count(width, height, samples.size(), "from_rgba8");
  Image img(width, height);
  for (size_t i = 0; i < samples.size(); ++i) img.pixels[i] = samples[i] / 255.0f;
  return img;
}

Image from_rgba16(int width, int height, const std::vector<std::uint16_t>& samples) {
  check_count(width, height, samples.size(), "from_rgba16");
  Image img(width, height);
  for (size_t i = 0; i < samples.size(); ++i) img.pixels[i] = static_cast<float>(samples[i] / 65535.0);
  return img;
}

}  // namespace surf2d
