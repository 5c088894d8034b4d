#include "strokes/filters.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#include <opencv2/xphoto.hpp>

#include <algorithm>
#include <cmath>

namespace surf2d::strokes {

const char* filter_name(Filter f) {
  switch (f) {
    case Filter::None: return "none";
    case Filter::Stylization: return "stylization";
    case Filter::Pencil: return "pencil";
    case Filter::PencilColor: return "pencil-colour";
    case Filter::Oil: return "oil";
    case Filter::Detail: return "detail";
  }
  return "?";
}

std::optional<Filter> parse_filter(const std::string& s) {
  for (Filter f : {Filter::None, Filter::Stylization, Filter::Pencil, Filter::PencilColor, Filter::Oil, Filter::Detail})
    if (s == filter_name(f)) return f;
  if (s == "pencil-color") return Filter::PencilColor;
  return std::nullopt;
}

photo::Photo artistic_filter(const photo::Photo& in, Filter f) {
  if (f == Filter::None || in.pixel_count() == 0) return in;
  const int W = in.width, H = in.height, C = in.channels, colors = in.color_channels();
  cv::Mat src(H, W, CV_8UC3);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float* p = in.pixel(x, y);
      cv::Vec3b& v = src.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c)  // OpenCV's order is BGR
        v[2 - c] = static_cast<std::uint8_t>(std::lround(std::clamp(p[colors == 1 ? 0 : c], 0.0f, 1.0f) * 255));
    }
  cv::Mat dst;
  switch (f) {
    case Filter::Stylization: cv::stylization(src, dst, 60, 0.45f); break;
    case Filter::Pencil: {
      cv::Mat grey, color;
      cv::pencilSketch(src, grey, color, 60, 0.07f, 0.02f);
      cv::cvtColor(grey, dst, cv::COLOR_GRAY2BGR);
      break;
    }
    case Filter::PencilColor: {
      cv::Mat grey;
      cv::pencilSketch(src, grey, dst, 60, 0.07f, 0.02f);
      break;
    }
    case Filter::Oil: cv::xphoto::oilPainting(src, dst, 7, 1, cv::COLOR_BGR2Lab); break;
    case Filter::Detail: cv::detailEnhance(src, dst, 10, 0.15f); break;
    case Filter::None: break;
  }
  photo::Photo out = in;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const cv::Vec3b v = dst.at<cv::Vec3b>(y, x);
      float* p = out.pixel(x, y);
      if (colors == 1) {
        p[0] = (0.2126f * v[2] + 0.7152f * v[1] + 0.0722f * v[0]) / 255.0f;
      } else {
        for (int c = 0; c < 3; ++c) p[c] = v[2 - c] / 255.0f;
      }
      (void)C;
    }
  return out;
}

}  // namespace surf2d::strokes
