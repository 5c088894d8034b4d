#include "cornsweet/measures.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "offset/curve.h"

namespace surf2d::cornsweet {
namespace {

float bilinear(const Plane& pl, Vec2 p) { return sample_bilinear(pl, p.x, p.y); }

}  // namespace

Measures measure(const photo::Photo& input, const LinearImage& in, const photo::Photo& output,
                 const std::vector<FittedCurve>& curves, const SideMap& sides, double reach, double d) {
  if (output.width != input.width || output.height != input.height || output.channels != input.channels)
    throw ArgumentError("cornsweet: measure: input and output differ in size or layout");
  Measures m;
  const std::size_t n = input.pixel_count();
  const int C = input.channels, colours = input.colour_channels(), depth = input.bit_depth;
  const int top = depth == 16 ? 65535 : 255;
  long long ends = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool clipped = false, at_end = false;
    for (int c = 0; c < colours; ++c) {
      const int a = photo::to_code(input.samples[i * C + c], depth), b = photo::to_code(output.samples[i * C + c], depth);
      if (a == 0 || a == top) at_end = true;
      if ((b == 0 && a != 0) || (b == top && a != top)) clipped = true;
    }
    m.clipped_pixels += clipped;
    ends += at_end;
  }
  m.clipped = double(m.clipped_pixels) / n;
  m.input_at_ends = double(ends) / n;
  const LinearImage out = linearize(output);
  double sum_in = 0, sum_out = 0;
  for (const FittedCurve& fc : curves) {
    const auto fr = offset::frames(fc.curve);
    for (std::size_t i = 0; i < fr.size(); ++i) {
      const Vec2 q = fc.curve.points[i], nrm = fr[i].normal;
      sum_in += std::abs(bilinear(in.L, q + d * nrm) - bilinear(in.L, q - d * nrm));
      sum_out += std::abs(bilinear(out.L, q + d * nrm) - bilinear(out.L, q - d * nrm));
    }
  }
  m.contrast_gain = sum_in > 0 ? sum_out / sum_in : 1;
  double far_sum = 0, all_sum = 0;
  long long far = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double diff = std::abs(out.L.v[i] - in.L.v[i]);
    all_sum += diff;
    if (sides.distance.v.size() == n && sides.distance.v[i] > reach) {
      far_sum += diff;
      ++far;
    }
  }
  m.mean_change = all_sum / n;
  m.halo = far > 0 ? far_sum / far : 0;
  m.halo_region = double(far) / n;
  return m;
}

std::vector<double> scanline(const Plane& Y, bool row, int index) {
  if (row ? (index < 0 || index >= Y.height) : (index < 0 || index >= Y.width))
    throw ArgumentError(std::string("cornsweet: scan line ") + (row ? "row " : "column ") + std::to_string(index) +
                        " is outside the " + std::to_string(Y.width) + " x " + std::to_string(Y.height) + " image");
  std::vector<double> v;
  const int len = row ? Y.width : Y.height;
  for (int k = 0; k < len; ++k) v.push_back(row ? Y.at(k, index) : Y.at(index, k));
  return v;
}

std::string scanline_svg(const std::vector<PlotSeries>& series, const std::string& title, const std::string& axis) {
  std::size_t len = 0;
  for (const auto& s : series) len = std::max(len, s.values.size());
  const double W = 720, H = 300, ml = 48, mr = 16, mt = 28, mb = 36;
  const double pw = W - ml - mr, ph = H - mt - mb;
  auto X = [&](double k) { return ml + (len > 1 ? k / (len - 1) : 0) * pw; };
  auto Yc = [&](double y) { return mt + (1 - std::clamp(y, 0.0, 100.0) / 100) * ph; };
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
     << " " << H << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  os << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  auto esc = [](const std::string& s) {
    std::string o;
    for (char c : s) o += c == '<' ? std::string("&lt;") : c == '&' ? std::string("&amp;") : c == '>' ? std::string("&gt;") : std::string(1, c);
    return o;
  };
  os << "<text x=\"" << ml << "\" y=\"18\" font-size=\"13\">" << esc(title) << "</text>\n";
  for (int t = 0; t <= 100; t += 20) {
    os << "<line x1=\"" << ml << "\" x2=\"" << ml + pw << "\" y1=\"" << Yc(t) << "\" y2=\"" << Yc(t)
       << "\" stroke=\"#e4e4e4\"/>\n";
    os << "<text x=\"" << ml - 6 << "\" y=\"" << Yc(t) + 4 << "\" text-anchor=\"end\">" << t << "</text>\n";
  }
  const int xt = len > 10 ? static_cast<int>(std::pow(10, std::floor(std::log10(len / 2.0)))) : 1;
  for (std::size_t k = 0; k < len; k += xt)
    os << "<text x=\"" << X(k) << "\" y=\"" << mt + ph + 16 << "\" text-anchor=\"middle\">" << k << "</text>\n";
  os << "<text x=\"" << ml + pw / 2 << "\" y=\"" << H - 4 << "\" text-anchor=\"middle\">" << esc(axis) << "</text>\n";
  os << "<text x=\"12\" y=\"" << mt + ph / 2 << "\" transform=\"rotate(-90 12 " << mt + ph / 2
     << ")\" text-anchor=\"middle\">luminance Y</text>\n";
  os << "<rect x=\"" << ml << "\" y=\"" << mt << "\" width=\"" << pw << "\" height=\"" << ph
     << "\" fill=\"none\" stroke=\"#888\"/>\n";
  for (std::size_t s = 0; s < series.size(); ++s) {
    os << "<polyline fill=\"none\" stroke=\"" << series[s].colour << "\" stroke-width=\"1.3\" points=\"";
    for (std::size_t k = 0; k < series[s].values.size(); ++k) os << X(k) << "," << Yc(series[s].values[k]) << " ";
    os << "\"/>\n";
  }
  // the legend, on a white box in the top right corner
  os << "<rect x=\"" << ml + pw - 136 << "\" y=\"" << mt + 4 << "\" width=\"132\" height=\"" << 14.0 * series.size() + 6
     << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#bbb\"/>\n";
  for (std::size_t s = 0; s < series.size(); ++s) {
    const double ly = mt + 18 + 14.0 * s;
    os << "<line x1=\"" << ml + pw - 130 << "\" x2=\"" << ml + pw - 110 << "\" y1=\"" << ly - 4 << "\" y2=\"" << ly - 4
       << "\" stroke=\"" << series[s].colour << "\" stroke-width=\"2\"/>\n";
    os << "<text x=\"" << ml + pw - 104 << "\" y=\"" << ly << "\">" << esc(series[s].name) << "</text>\n";
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace surf2d::cornsweet
