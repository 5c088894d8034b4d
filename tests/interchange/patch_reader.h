#pragma once
// Test helpers: read back what the PDF / PostScript writers wrote — the
// objects and streams of a PDF, the ASCII85 + Flate data of a PostScript
// file, and the ShadingType 7 patch data itself (flags 0..3 resolved into
// full patches). Written from ISO 32000-1 §8.7.4.5.8, independently of the
// writer, so that a wrong orientation or flag in the writer shows up here.
#include <zlib.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace surf2d::test {

inline std::string inflate_bytes(const std::string& in) {
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) throw std::runtime_error("inflateInit");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  zs.avail_in = static_cast<uInt>(in.size());
  std::string out;
  char buf[1 << 16];
  int rc;
  do {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof buf;
    rc = inflate(&zs, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&zs);
      throw std::runtime_error("inflate failed");
    }
    out.append(buf, sizeof buf - zs.avail_out);
  } while (rc != Z_STREAM_END);
  inflateEnd(&zs);
  return out;
}

inline std::string ascii85_decode(const std::string& in) {
  std::string out;
  std::uint32_t v = 0;
  int n = 0;
  for (size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (c == '~') break;
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (c == 'z' && n == 0) {
      out.append(4, '\0');
      continue;
    }
    if (c < '!' || c > 'u') throw std::runtime_error("bad ascii85 character");
    v = v * 85 + static_cast<std::uint32_t>(c - '!');
    if (++n == 5) {
      for (int k = 3; k >= 0; --k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
      v = 0;
      n = 0;
    }
  }
  if (n > 0) {
    for (int k = n; k < 5; ++k) v = v * 85 + 84;
    for (int k = 0; k < n - 1; ++k) out.push_back(static_cast<char>((v >> (8 * (3 - k))) & 0xff));
  }
  return out;
}

/// A decoded patch: PDF points p_ij (i, j in 0..3) and colours c00 c03 c33 c30.
struct DecodedPatch {
  std::array<std::array<double, 2>, 16> p;  // index 4 i + j
  std::array<std::array<double, 3>, 4> c;
};

/// Decodes ShadingType 7 data with 8-bit flags.
inline std::vector<DecodedPatch> decode_type7(const std::string& data, int coord_bits, int color_bits,
                                              const std::array<double, 4>& decode) {
  static constexpr int order[16][2] = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 3}, {2, 3}, {3, 3}, {3, 2},
                                       {3, 1}, {3, 0}, {2, 0}, {1, 0}, {1, 1}, {1, 2}, {2, 2}, {2, 1}};
  size_t pos = 0;
  auto get = [&](int bits) {
    std::uint64_t v = 0;
    for (int k = 0; k < bits / 8; ++k) {
      if (pos >= data.size()) throw std::runtime_error("truncated patch data");
      v = (v << 8) | static_cast<unsigned char>(data[pos++]);
    }
    return v;
  };
  const double cmax = static_cast<double>((1ULL << coord_bits) - 1), kmax = static_cast<double>((1ULL << color_bits) - 1);
  std::vector<DecodedPatch> out;
  while (pos < data.size()) {
    const int flag = static_cast<int>(get(8));
    DecodedPatch q{};
    int first = 0, first_color = 0;
    if (flag != 0) {
      if (out.empty()) throw std::runtime_error("first patch has a non-zero flag");
      const DecodedPatch& prev = out.back();
      static constexpr int edge[4][4] = {{0, 0, 0, 0}, {3, 4, 5, 6}, {6, 7, 8, 9}, {9, 10, 11, 0}};
      static constexpr int cedge[4][2] = {{0, 0}, {1, 2}, {2, 3}, {3, 0}};
      if (flag > 3) throw std::runtime_error("bad flag");
      for (int k = 0; k < 4; ++k) {
        const int src = edge[flag][k];
        q.p[4 * order[k][0] + order[k][1]] = prev.p[4 * order[src][0] + order[src][1]];
      }
      q.c[0] = prev.c[cedge[flag][0]];
      q.c[1] = prev.c[cedge[flag][1]];
      first = 4;
      first_color = 2;
    }
    for (int k = first; k < 16; ++k) {
      const double x = decode[0] + static_cast<double>(get(coord_bits)) * (decode[1] - decode[0]) / cmax;
      const double y = decode[2] + static_cast<double>(get(coord_bits)) * (decode[3] - decode[2]) / cmax;
      q.p[4 * order[k][0] + order[k][1]] = {x, y};
    }
    for (int k = first_color; k < 4; ++k)
      for (int ch = 0; ch < 3; ++ch) q.c[k][ch] = static_cast<double>(get(color_bits)) / kmax;
    out.push_back(q);
  }
  return out;
}

/// The streams of a PDF whose dictionaries contain `key` (e.g. "/ShadingType 7"),
/// in file order, inflated when /FlateDecode. Checks /Length against the data.
inline std::vector<std::string> pdf_streams(const std::string& pdf, const std::string& key,
                                            std::vector<std::string>* dicts = nullptr) {
  std::vector<std::string> out;
  size_t at = 0;
  while ((at = pdf.find(key, at)) != std::string::npos) {
    const size_t dict_start = pdf.rfind("<<", at);
    const size_t s = pdf.find("stream\n", at);
    if (s == std::string::npos) throw std::runtime_error("no stream after " + key);
    const std::string dict = pdf.substr(dict_start, s - dict_start);
    const size_t lpos = dict.find("/Length ");
    if (lpos == std::string::npos) throw std::runtime_error("stream without /Length");
    const size_t length = std::stoul(dict.substr(lpos + 8));
    const size_t begin = s + 7;
    if (pdf.compare(begin + length, 10, "\nendstream") != 0) throw std::runtime_error("/Length does not end the stream");
    std::string data = pdf.substr(begin, length);
    if (dict.find("/FlateDecode") != std::string::npos) data = inflate_bytes(data);
    out.push_back(data);
    if (dicts) dicts->push_back(dict);
    at = begin + length;
  }
  return out;
}

}  // namespace surf2d::test
