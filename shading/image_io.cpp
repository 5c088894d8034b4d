#include "shading/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <cctype>
#include <cstring>

#include "gradmesh/image.h"
#include "gradmesh/png.h"
#include "core/atomic_file.h"
#include "core/errors.h"

namespace surf2d::shading {
namespace {

/// OpenEXR output into memory (then one atomic write).
class MemoryStream : public Imf::OStream {
 public:
  MemoryStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    if (pos_ + static_cast<size_t>(n) > data_.size()) data_.resize(pos_ + n);
    std::memcpy(data_.data() + pos_, c, n);
    pos_ += n;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
  size_t pos_ = 0;
};

}  // namespace

void write_float_image(const std::filesystem::path& path, int width, int height,
                       const std::vector<FloatChannel>& channels, double lo, double hi) {
  if (channels.empty()) throw ArgumentError("write_float_image: no channel");
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const size_t n = static_cast<size_t>(width) * height;
  if (ext == ".png") {
    Image img(width, height);
    const double span = hi > lo ? hi - lo : 1;
    for (size_t i = 0; i < n; ++i) {
      const float v = static_cast<float>(std::clamp((channels[0].data[i] - lo) / span, 0.0, 1.0));
      float* p = img.pixels.data() + i * 4;
      p[0] = p[1] = p[2] = v;
      p[3] = 1;
    }
    write_png(img, path, 16);
    return;
  }
  if (ext != ".exr") throw ArgumentError(path.string() + ": use *.exr (float) or *.png (16-bit grey)");
  MemoryStream out;
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const auto& c : channels) header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(out, header);
    Imf::FrameBuffer fb;
    for (const auto& c : channels)
      fb.insert(c.name, Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(c.data)),
                                   sizeof(float), sizeof(float) * width));
    file.setFrameBuffer(fb);
    file.writePixels(height);
  } catch (const std::exception& e) {
    throw IoError(path.string() + ": cannot encode OpenEXR: " + e.what());
  }
  write_bytes_atomic(path, out.data());
}

}  // namespace surf2d::shading
