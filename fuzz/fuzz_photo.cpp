// The photo readers (photo/io.cpp: libpng, libjpeg-turbo, libtiff and Exiv2
// for the metadata): any bytes as a PNG, JPEG or TIFF. A photo that decodes
// must agree with its probed header, hold samples in [0, 1], survive the EXIF
// orientation, and re-encode: PNG and TIFF to the same codes at its depth,
// JPEG to the same size. Every warning is a user's message.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz/harness.h"
#include "photo/io.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data.data());
  photo::ReadOptions ro;
  ro.max_pixels = 1 << 18;  // larger headers must be refused before decoding (and keep runs fast)
  photo::PhotoInfo info;
  const bool probed = fuzz::expect_input_errors([&] { info = photo::probe_photo(bytes, data.size(), fuzz::kInputName); });
  photo::Photo p;
  Warnings warnings;
  if (!fuzz::expect_input_errors([&] { p = photo::decode_photo(bytes, data.size(), fuzz::kInputName, ro, &warnings); }))
    return;
  for (const auto& w : warnings) fuzz::check_message(w, "");
  fuzz::expect(probed, "decode_photo read a file probe_photo refused");
  fuzz::expect(info.width == p.width && info.height == p.height && info.channels == p.channels &&
                   info.bit_depth == p.bit_depth && info.orientation == p.meta.orientation,
               "probe_photo's header differs from the decoded photo");
  fuzz::expect(p.width >= 1 && p.height >= 1 && p.channels >= 1 && p.channels <= 4 &&
                   (p.bit_depth == 8 || p.bit_depth == 16),
               "decoded a photo of an impossible layout");
  fuzz::expect(p.pixel_count() <= std::size_t(1) << 18, "decoded a photo over the pixel limit");
  fuzz::expect(p.samples.size() == p.pixel_count() * std::size_t(p.channels), "wrong number of samples");
  bool in_range = true;
  for (float v : p.samples) in_range = in_range && std::isfinite(v) && v >= 0 && v <= 1;
  fuzz::expect(in_range, "a sample outside [0, 1]");

  for (photo::Format f : {photo::Format::Png, photo::Format::Tiff, photo::Format::Jpeg}) {
    Warnings ww;
    const std::vector<std::uint8_t> enc = photo::encode_photo(p, f, {}, &ww);
    const photo::Photo back = photo::decode_photo(enc.data(), enc.size(), "round-trip");
    const std::string what = std::string("re-encoded as ") + photo::format_name(f) + ": ";
    fuzz::expect(back.width == p.width && back.height == p.height, what + "the size changed");
    if (f == photo::Format::Jpeg) {
      fuzz::expect(back.colour_channels() == p.colour_channels(), what + "grey / colour changed");
      continue;
    }
    fuzz::expect(back.channels == p.channels && back.bit_depth == p.bit_depth, what + "the layout changed");
    if (f == photo::Format::Tiff && p.meta.premultiplied_alpha) continue;  // premultiplied again on writing: lossy
    std::size_t changed = 0;
    for (std::size_t i = 0; i < p.samples.size(); ++i)
      changed += photo::to_code(back.samples[i], p.bit_depth) != photo::to_code(p.samples[i], p.bit_depth);
    fuzz::expect(changed == 0, what + std::to_string(changed) + " samples changed");
  }
  const int o = p.meta.orientation;
  const int w = p.width, h = p.height;
  photo::apply_orientation(p);
  const bool swapped = o >= 5 && o <= 8;
  fuzz::expect(p.meta.orientation == 1 && p.width == (swapped ? h : w) && p.height == (swapped ? w : h),
               "apply_orientation: wrong size or orientation left");
}
