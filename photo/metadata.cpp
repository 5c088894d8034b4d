// EXIF / XMP / IPTC through Exiv2, on encoded bytes in memory. The pixels and
// the ICC profile are the codecs' business; this file only carries the rest.
#include <exiv2/exiv2.hpp>

#include <mutex>
#include <set>

#include "photo/detail/codecs.h"

namespace surf2d::photo {

struct Metadata::Carried {
  Exiv2::ExifData exif;
  Exiv2::XmpData xmp;
  Exiv2::IptcData iptc;
};

namespace detail {
namespace {

void init_exiv2() {
  static std::once_flag once;
  std::call_once(once, [] {
    Exiv2::LogMsg::setLevel(Exiv2::LogMsg::mute);
    Exiv2::XmpParser::initialize();  // before any multi-threaded use
  });
}

/// IFD0 tags that describe one file's pixel layout: never copied into another
/// file (the encoder writes its own). Also the ICC profile tag (the codecs
/// carry the profile).
bool structural(const std::string& key) {
  static const std::set<std::string> tags = {
      "Exif.Image.NewSubfileType", "Exif.Image.SubfileType", "Exif.Image.ImageWidth", "Exif.Image.ImageLength",
      "Exif.Image.BitsPerSample", "Exif.Image.Compression", "Exif.Image.PhotometricInterpretation",
      "Exif.Image.FillOrder", "Exif.Image.StripOffsets", "Exif.Image.SamplesPerPixel", "Exif.Image.RowsPerStrip",
      "Exif.Image.StripByteCounts", "Exif.Image.PlanarConfiguration", "Exif.Image.Predictor",
      "Exif.Image.ColorMap", "Exif.Image.TileWidth", "Exif.Image.TileLength", "Exif.Image.TileOffsets",
      "Exif.Image.TileByteCounts", "Exif.Image.SubIFDs", "Exif.Image.ExtraSamples", "Exif.Image.SampleFormat",
      "Exif.Image.JPEGTables", "Exif.Image.JPEGProc", "Exif.Image.JPEGInterchangeFormat",
      "Exif.Image.JPEGInterchangeFormatLength", "Exif.Image.YCbCrCoefficients", "Exif.Image.YCbCrSubSampling",
      "Exif.Image.YCbCrPositioning", "Exif.Image.InterColorProfile", "Exif.Image.XMLPacket",
      "Exif.Image.IPTCNAA", "Exif.Image.ImageResources", "Exif.Image.PrintImageMatching"};
  return tags.count(key) > 0;
}

}  // namespace

void read_metadata(const std::uint8_t* data, std::size_t size, const std::string& source, Metadata& meta,
                   Warnings* warnings) {
  init_exiv2();
  try {
    auto image = Exiv2::ImageFactory::open(data, static_cast<long>(size));
    if (!image.get()) return;
    image->readMetadata();
    auto carried = std::make_shared<Metadata::Carried>();
    for (const auto& d : image->exifData())
      if (!structural(d.key()) && d.groupName() != "Thumbnail") carried->exif.add(d);
    carried->xmp = image->xmpData();
    carried->iptc = image->iptcData();
    const auto it = carried->exif.findKey(Exiv2::ExifKey("Exif.Image.Orientation"));
    if (it != carried->exif.end() && it->count() > 0) {
      const long o = it->toLong();
      if (o >= 1 && o <= 8) {
        meta.orientation = static_cast<int>(o);
      } else if (warnings) {
        warnings->push_back(source + ": EXIF orientation " + std::to_string(o) + " is not 1..8; ignored");
      }
    }
    meta.has_exif = !carried->exif.empty();
    meta.has_xmp = !carried->xmp.empty();
    meta.has_iptc = !carried->iptc.empty();
    if (meta.has_exif || meta.has_xmp || meta.has_iptc) meta.carried = std::move(carried);
  } catch (const std::exception& e) {
    if (warnings)
      warnings->push_back(source + ": its EXIF / XMP / IPTC metadata cannot be read (" + e.what() +
                          "); it is not carried to the output");
  }
}

std::vector<std::uint8_t> write_metadata(std::vector<std::uint8_t> encoded, const Photo& photo, Warnings* warnings) {
  init_exiv2();
  try {
    auto image = Exiv2::ImageFactory::open(encoded.data(), static_cast<long>(encoded.size()));
    if (!image.get()) throw std::runtime_error("Exiv2 cannot open the encoded image");
    image->readMetadata();  // keeps what the encoder wrote (the ICC profile)
    Exiv2::ExifData exif;
    Exiv2::XmpData xmp;
    Exiv2::IptcData iptc;
    if (photo.meta.carried) {
      exif = photo.meta.carried->exif;
      xmp = photo.meta.carried->xmp;
      iptc = photo.meta.carried->iptc;
    }
    const int o = photo.meta.orientation >= 1 && photo.meta.orientation <= 8 ? photo.meta.orientation : 1;
    if (!exif.empty() || o != 1) exif["Exif.Image.Orientation"] = std::uint16_t(o);
    if (exif.findKey(Exiv2::ExifKey("Exif.Photo.PixelXDimension")) != exif.end())
      exif["Exif.Photo.PixelXDimension"] = std::uint32_t(photo.width);
    if (exif.findKey(Exiv2::ExifKey("Exif.Photo.PixelYDimension")) != exif.end())
      exif["Exif.Photo.PixelYDimension"] = std::uint32_t(photo.height);
    if (xmp.findKey(Exiv2::XmpKey("Xmp.tiff.Orientation")) != xmp.end()) xmp["Xmp.tiff.Orientation"] = std::to_string(o);
    image->setExifData(exif);
    image->setXmpData(xmp);
    image->setIptcData(iptc);
    image->writeMetadata();
    Exiv2::BasicIo& io = image->io();
    io.open();
    io.seek(0, Exiv2::BasicIo::beg);
    const long n = static_cast<long>(io.size());
    std::vector<std::uint8_t> out(static_cast<std::size_t>(n));
    if (n > 0 && io.read(out.data(), n) != n) throw std::runtime_error("short read of the rewritten image");
    io.close();
    return out;
  } catch (const std::exception& e) {
    if (warnings)
      warnings->push_back(std::string("the EXIF / XMP / IPTC metadata could not be written (") + e.what() +
                          "); the image is saved without it");
    return encoded;
  }
}

}  // namespace detail
}  // namespace surf2d::photo
