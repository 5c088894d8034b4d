// surf2d-modules: shading photo strokes
// surf2d intrinsic: shade and light drawn with shading curves on an intrinsic
// image decomposition (dissertation §8.2.2; docs/strokes.md), recomposed as
// reflectance x shading.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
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
  bool linear = false, no_side_correction = false;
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
      sub.add_option("--reflectance,-r", a->reflectance, "the reflectance image R (.png, .jpg, .tif; - for standard input)")->required();
      sub.add_option("--shading,-s", a->shading, "the shading image S, R's size")->required();
      sub.add_option("--curves,-c", a->curves,
                     "a shading drawing (*.json or *.svg, docs/shading.md) in R's pixels (the view is [0, W] x [0, H])")
          ->required();
      sub.add_option("-o,--output", a->output, "the recomposed image R S' (- for a PNG on standard output)")->required();
      sub.add_option("--mode", a->mode,
                     "replace (default): S' is the drawing rendered; add: the drawing's heights added to S in L*")
          ->check(one_of({"replace", "add"}));
      sub.add_option("--shading-out", a->shading_out, "also write S'");
      sub.add_flag("--linear", a->linear, "the images hold linear light (the MIT data set's 16-bit PNGs), not sRGB");
      sub.add_flag("--no-side-correction", a->no_side_correction,
                   "--mode add: the heights as rendered, without the wrong-side zeroing and fill at the curves");
      sub.add_option("--bit-depth", a->bit_depth, "8 or 16 (default: the reflectance's)")->check(one_of({"8", "16"}));
      sub.add_option("--max-megapixels", a->max_megapixels, "refuse larger images (default 100)")
          ->check(number_range(0.001, 1e6));
      return [a] {
        if (a->no_side_correction && a->mode != "add")
          throw ArgumentError("--no-side-correction is for --mode add (replace uses the drawing as rendered)");
        if (is_stdio(a->shading_out))
          throw ArgumentError("--shading-out -: standard output can carry only -o's image; give --shading-out a file");
        const std::array<std::string, 3> inputs{a->reflectance, a->shading, a->curves};
        if (std::count_if(inputs.begin(), inputs.end(), [](const std::string& p) { return is_stdio(p); }) > 1)
          throw ArgumentError("'-' (standard input) can be given to one of --reflectance, --shading and --curves only");
        for (const auto& o : {std::pair<std::string, std::string>{"-o", a->output}, {"--shading-out", a->shading_out}}) {
          if (o.second.empty() || is_stdio(o.second)) continue;
          if (!photo::format_from_extension(o.second))
            throw ArgumentError(o.first + " " + o.second + ": unknown image extension; use .png, .jpg or .tif");
          check_output_path(o.second, o.first);
          for (const std::string* in : {&a->reflectance, &a->shading, &a->curves})
            if (same_file(o.second, *in)) throw ArgumentError(o.first + " " + o.second + ": would overwrite an input");
        }
        for (const auto& [opt, path] : {std::pair<std::string, std::string>{"--reflectance", a->reflectance},
                                        {"--shading", a->shading}, {"--curves", a->curves}}) {
          std::error_code ec;  // (a missing input names its option; bad input, exit 1)
          if (!is_stdio(path) && !fs::exists(path, ec)) throw IoError(opt + " " + path + ": no such file");
        }
        // "-": standard input (a photo by its first bytes; a drawing is an SVG when it starts with '<')
        const std::string curves_text =
            is_stdio(a->curves) ? read_input_file(a->curves, "a shading drawing (JSON or SVG)") : std::string();
        const std::string e = is_stdio(a->curves) ? (text_looks_like_xml(curves_text) ? ".svg" : ".json") : ext_of(a->curves);
        if (e != ".json" && e != ".svg")
          throw ArgumentError("--curves " + a->curves + ": use a shading drawing, *.json or *.svg");
        photo::ReadOptions ro;
        ro.max_pixels = a->max_megapixels * 1e6;
        Warnings w;
        const auto read_image = [&](const std::string& path) {
          if (!is_stdio(path)) return photo::read_photo(path, ro, &w);
          const std::string bytes = read_input_file(path, "a photograph (PNG, JPEG or TIFF)");
          return photo::decode_photo(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), input_name(path), ro, &w);
        };
        photo::Photo R = read_image(a->reflectance), S = read_image(a->shading);
        photo::apply_orientation(R);
        photo::apply_orientation(S);
        shading::ShadingDrawing drawing;
        if (e == ".svg") {
          const svg::Document doc = is_stdio(a->curves) ? svg::parse_svg(curves_text, "<stdin>") : svg::read_svg(a->curves);
          Warnings sw = doc.warnings;
          drawing = shading::from_svg(doc, {}, sw);
          warn_all(sw);
        } else {
          drawing = is_stdio(a->curves) ? shading::parse_drawing(curves_text, "<stdin>") : shading::read_drawing(a->curves);
        }
        const strokes::IntrinsicResult r = strokes::recompose(
            R, S, std::move(drawing), a->mode == "add" ? strokes::IntrinsicMode::Add : strokes::IntrinsicMode::Replace,
            a->linear, !a->no_side_correction);
        warn_all(w);
        warn_all(r.warnings, input_name(a->curves));
        if (r.lightness_cut > 0)
          warn(input_name(a->curves) + ": " + std::to_string(r.lightness_cut) +
               " pixel(s) of the shading went beyond L* 0..100 and were cut there; lower the curves' heights");
        photo::WriteOptions wo;
        wo.bit_depth = a->bit_depth;
        if (is_stdio(a->output)) {  // a pipeline: a PNG on standard output
          const std::vector<std::uint8_t> png = photo::encode_photo(r.image, photo::Format::Png, wo);
          write_stdout(std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
        } else {
          photo::write_photo(r.image, a->output, wo);
        }
        if (!a->shading_out.empty()) photo::write_photo(r.shading, a->shading_out, wo);
        return 0;
      };
    },
    "use smaller images"}};

}  // namespace
}  // namespace surf2d::app
