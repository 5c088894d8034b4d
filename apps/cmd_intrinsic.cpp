// surf2d-modules: shading photo strokes
// surf2d intrinsic: shade and light drawn with shading curves on an intrinsic
// image decomposition (dissertation §8.2.2; docs/strokes.md), recomposed as
// reflectance x shading.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>

#include "apps/command.h"
#include "apps/common.h"
#include "apps/validators.h"
#include "apps/diagnostics.h"
#include "photo/io.h"
#include "shading/drawing.h"
#include "shading/svg_import.h"
#include "strokes/intrinsic.h"
#include "svg/document.h"

namespace surf2d::app {
namespace {

namespace fs = std::filesystem;

struct Args {
  std::string reflectance, shading, curves, output, shading_out, mode = "replace";
  bool linear = false;
  int bit_depth = 0;
  double max_megapixels = 100;
};

std::string ext_of(const std::string& p) {
  std::string e = fs::path(p).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

CommandRegistration reg{{
    "intrinsic",
    "Shading curves on an intrinsic image: reflectance x (a drawn or modified shading) (chapter 8.2.2)",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<Args>();
      sub.add_option("--reflectance,-r", a->reflectance, "the reflectance image R (.png, .jpg, .tif)")->required();
      sub.add_option("--shading,-s", a->shading, "the shading image S, R's size")->required();
      sub.add_option("--curves,-c", a->curves,
                     "a shading drawing (*.json or *.svg, docs/shading.md) in R's pixels (the view is [0, W] x [0, H])")
          ->required();
      sub.add_option("-o,--output", a->output, "the recomposed image R S'")->required();
      sub.add_option("--mode", a->mode,
                     "replace (default): S' is the drawing rendered; add: the drawing's heights added to S in L*")
          ->check(one_of({"replace", "add"}));
      sub.add_option("--shading-out", a->shading_out, "also write S'");
      sub.add_flag("--linear", a->linear, "the images hold linear light (the MIT data set's 16-bit PNGs), not sRGB");
      sub.add_option("--bit-depth", a->bit_depth, "8 or 16 (default: the reflectance's)")->check(one_of({"8", "16"}));
      sub.add_option("--max-megapixels", a->max_megapixels, "refuse larger images (default 100)")
          ->check(number_range(0.001, 1e6));
      return [a] {
        for (const auto& o : {std::pair<std::string, std::string>{"-o", a->output}, {"--shading-out", a->shading_out}}) {
          if (o.second.empty()) continue;
          if (!photo::format_from_extension(o.second))
            throw ArgumentError(o.first + " " + o.second + ": unknown image extension; use .png, .jpg or .tif");
          check_output_path(o.second, o.first);
          for (const std::string* in : {&a->reflectance, &a->shading, &a->curves})
            if (same_file(o.second, *in)) throw ArgumentError(o.first + " " + o.second + ": would overwrite an input");
        }
        for (const auto& [opt, path] : {std::pair<std::string, std::string>{"--reflectance", a->reflectance},
                                        {"--shading", a->shading}, {"--curves", a->curves}}) {
          std::error_code ec;  // (a missing input names its option; bad input, exit 1)
          if (!fs::exists(path, ec)) throw IoError(opt + " " + path + ": no such file");
        }
        const std::string e = ext_of(a->curves);
        if (e != ".json" && e != ".svg")
          throw ArgumentError("--curves " + a->curves + ": use a shading drawing, *.json or *.svg");
        photo::ReadOptions ro;
        ro.max_pixels = a->max_megapixels * 1e6;
        Warnings w;
        photo::Photo R = photo::read_photo(a->reflectance, ro, &w), S = photo::read_photo(a->shading, ro, &w);
        photo::apply_orientation(R);
        photo::apply_orientation(S);
        shading::ShadingDrawing drawing;
        if (e == ".svg") {
          const svg::Document doc = svg::read_svg(a->curves);
          Warnings sw = doc.warnings;
          drawing = shading::from_svg(doc, {}, sw);
          warn_all(sw);
        } else {
          drawing = shading::read_drawing(a->curves);
        }
        const strokes::IntrinsicResult r = strokes::recompose(
            R, S, std::move(drawing), a->mode == "add" ? strokes::IntrinsicMode::Add : strokes::IntrinsicMode::Replace,
            a->linear);
        warn_all(w);
        warn_all(r.warnings, a->curves);
        if (r.lightness_cut > 0)
          warn(a->curves + ": " + std::to_string(r.lightness_cut) +
               " pixel(s) of the shading went beyond L* 0..100 and were cut there; lower the curves' heights");
        photo::WriteOptions wo;
        wo.bit_depth = a->bit_depth;
        photo::write_photo(r.image, a->output, wo);
        if (!a->shading_out.empty()) photo::write_photo(r.shading, a->shading_out, wo);
        return 0;
      };
    },
    "use smaller images"}};

}  // namespace
}  // namespace surf2d::app
