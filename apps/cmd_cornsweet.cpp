// surf2d-modules: cornsweet photo strokes
// surf2d cornsweet IN -o OUT: selective contrast enhancement of photographs
// with Cornsweet surfaces (dissertation chapter 7; docs/cornsweet.md), and
// the baselines it is compared with. IN may be a directory (batch mode).
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <climits>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>

#include "apps/command.h"
#include "apps/common.h"
#include "apps/validators.h"
#include "apps/diagnostics.h"
#include "apps/memory_guard.h"
#include "apps/progress.h"
#include "cornsweet/baselines.h"
#include "cornsweet/cornsweet.h"
#include "cornsweet/debug.h"
#include "cornsweet/edge_image.h"
#include "cornsweet/measures.h"
#include "cornsweet/svg_edges.h"
#include "core/atomic_file.h"
#include "core/heap.h"
#include "core/parallel.h"
#include "photo/io.h"
#include "shading/drawing.h"
#include "strokes/debug.h"
#include "strokes/filters.h"
#include "strokes/shading_curves.h"
#include "strokes/strokes.h"

namespace surf2d::app {
namespace {

namespace fs = std::filesystem;
namespace cs = cornsweet;

enum class Method { Cornsweet, Unsharp, Trentacoste, LocalLaplacian };
const char* method_name(Method m) {
  switch (m) {
    case Method::Cornsweet: return "cornsweet";
    case Method::Unsharp: return "unsharp";
    case Method::Trentacoste: return "trentacoste";
    case Method::LocalLaplacian: return "local-laplacian";
  }
  return "?";
}
const char* method_color(Method m) {
  switch (m) {
    case Method::Cornsweet: return "#1f4fd8";
    case Method::Unsharp: return "#d81fb4";
    case Method::Trentacoste: return "#e07b00";
    case Method::LocalLaplacian: return "#8c564b";
  }
  return "black";
}

struct Args {
  std::string input, output;
  double lambda = 1;
  std::string sigma = "inf";
  double weight = 0.8;
  std::string edges = "auto";
  double threshold_extent = 15;
  double border_margin = -1;  // automatic
  std::string threshold_height = "13%";
  std::string method = "cornsweet";
  std::string plot;
  int row = -1, column = -1;
  std::string debug;
  int threads = 0, jobs = 0;
  int quality = 95;
  int bit_depth = 0;
  bool measures = false, times = false, quiet = false;
  std::string compare;  ///< empty: off; "all" or a comma-separated list of methods
  double max_megapixels = 100;
  double edge_low = 3, edge_high = 8;
  int min_length = 40;
  bool no_texture = false, image_range = false, strip_metadata = false;
  std::string format, suffix;
  // chapter 8 (strokes/)
  std::string strokes, channel = "luminance", filter = "none";
  std::string shading_curves;  ///< --strokes: also write the edges as shading curves (§8.1.2)
  double stroke_contrast = 3;
};

/// Pipeline memory per pixel, for the size limit's estimate (measured peak
/// RSS on photographs, rounded up: bench/cornsweet prints it).
constexpr double kBytesPerPixel = 160;

std::string fmt(double v, int precision = 3) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::optional<Method> parse_method(const std::string& s) {
  if (s == "cornsweet") return Method::Cornsweet;
  if (s == "unsharp") return Method::Unsharp;
  if (s == "trentacoste") return Method::Trentacoste;
  if (s == "local-laplacian") return Method::LocalLaplacian;
  return std::nullopt;
}

/// "13%" -> 0.13, "0.13" -> 0.13.
double parse_fraction(const std::string& s, const std::string& option) {
  std::string t = s;
  bool percent = !t.empty() && t.back() == '%';
  if (percent) t.pop_back();
  const auto v = parse_finite(t);
  if (!v || *v < 0) throw ArgumentError(option + ": '" + s + "' is not a non-negative number or percentage");
  return percent ? *v / 100 : *v;
}

double parse_sigma(const std::string& s) {
  if (lower(s) == "inf" || lower(s) == "infinity") return HUGE_VAL;
  const auto v = parse_finite(s);
  if (!v || !(*v > 0)) throw ArgumentError("--sigma: '" + s + "' must be a number of pixels > 0, or inf");
  return *v;
}

/// The extent the baselines use when --sigma is inf (they need a finite one):
/// a quarter of the shorter side.
double baseline_extent(double sigma, int w, int h) { return std::isfinite(sigma) ? sigma : 0.25 * std::min(w, h); }

struct Job {
  const Args* a;
  Method method;
  double sigma;
  double t_height;
  std::vector<Method> compare;
  int concurrent = 1;  ///< images processed at once (the memory guard's factor)
};

struct Outcome {
  Warnings warnings;
  std::string report;  // measures / times text
};

cs::Plane method_depth(Method m, const cs::LinearImage& lin, double sigma, double lambda) {
  const double g = sigma / 3;  // the Gaussian's reach (3 sigma_G) is the profile extent
  switch (m) {
    case Method::Unsharp: return cs::unsharp_mask(lin.L, g, lambda);
    case Method::Trentacoste: return cs::trentacoste(lin.L, lin.lstar, g, lambda);
    case Method::LocalLaplacian: {
      cs::LocalLaplacianOptions o;
      return cs::local_laplacian(lin.L, lambda, o);
    }
    case Method::Cornsweet: break;
  }
  return {};
}

std::string measures_text(const std::string& name, const cs::Measures& m) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(4);
  os << name << ": clipped " << m.clipped_pixels << " px (" << 100 * m.clipped << " %; input at the ends "
     << 100 * m.input_at_ends << " %), contrast gain across edges " << m.contrast_gain << ", halo " << m.halo
     << " (log10 Y, over " << 100 * m.halo_region << " % of the image), mean change " << m.mean_change;
  return os.str();
}

Outcome process(const std::string& path, const std::string& out, const Job& job) {
  // "-": the photo from standard input (its format from its first bytes)
  const std::string in = input_name(path);
  const bool from_stdin = is_stdio(path);
  const std::string bytes = from_stdin ? read_input_file(path, "a photograph (PNG, JPEG or TIFF)") : std::string();
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const Args& a = *job.a;
  Outcome res;
  photo::ReadOptions ro;
  ro.max_pixels = a.max_megapixels * 1e6;
  ro.bytes_per_pixel = kBytesPerPixel * (a.compare.empty() ? 1 : 2);
  {
    // the memory guard (apps/memory_guard.h), from the header alone
    const photo::PhotoInfo info = from_stdin ? photo::probe_photo(data, bytes.size(), in) : photo::probe_photo(path);
    const double pixels = double(info.width) * info.height;
    MemoryEstimate estimate;
    estimate.add("the process", baseline_bytes());
    estimate.add(std::to_string(job.concurrent) + " x the pipeline on a " + std::to_string(info.width) + " x " +
                     std::to_string(info.height) + " photo (" + fmt(ro.bytes_per_pixel) + " B per pixel)",
                 job.concurrent * pixels * ro.bytes_per_pixel);
    guard_memory(estimate, "cornsweet", Blame{false, in, job.concurrent > 1 ? "; or lower --jobs" : "", std::nullopt});
    // one photo at a time (in the main thread): the pipeline's fresh memory
    // in huge pages (core/heap.h; the thresholds are apps/main.cpp's)
    if (job.concurrent == 1) reserve_huge_page_heap(static_cast<std::size_t>(pixels * ro.bytes_per_pixel));
  }
  photo::Photo p = from_stdin ? photo::decode_photo(data, bytes.size(), in, ro, &res.warnings)
                             : photo::read_photo(path, ro, &res.warnings);
  photo::apply_orientation(p);
  if (!a.plot.empty()) {
    const bool row = a.row >= 0;
    const int index = row ? a.row : a.column, limit = row ? p.height : p.width;
    if (index >= limit)
      throw ArgumentError(std::string(row ? "--row " : "--column ") + std::to_string(index) + ": " + in + " has " +
                          std::to_string(limit) + (row ? " rows" : " columns") + " (0.." + std::to_string(limit - 1) +
                          ", after its EXIF orientation)");
  }
  if (!p.meta.icc.empty() && !photo::icc_is_srgb(p.meta.icc)) {
    const std::string d = photo::icc_description(p.meta.icc);
    res.warnings.push_back(in + ": its ICC profile" + (d.empty() ? "" : " '" + d + "'") +
                           " is not sRGB: luminance is computed as for sRGB (the profile is carried to the output "
                           "unchanged)");
  }
  cs::Options o;
  o.edges.low = a.edge_low;
  o.edges.high = a.edge_high;
  o.edges.min_length = a.min_length;
  o.surface.lambda = a.lambda;
  o.surface.extent = job.sigma;
  o.surface.weight = a.weight;
  o.surface.threshold_extent = a.threshold_extent;
  o.surface.border_margin = a.border_margin;
  o.surface.threshold_height = job.t_height;
  o.surface.use_textureness = !a.no_texture;
  o.surface.image_range = a.image_range;
  o.threads = a.threads;
  cs::Mask user_mask;
  cs::EdgeNetwork user_chains;
  cs::UserEdges user;
  if (a.edges != "auto") {
    if (lower(fs::path(a.edges).extension().string()) == ".svg") {
      Warnings sw;
      user_chains = cs::read_svg_edges(a.edges, p.width, p.height, &sw);
      for (const auto& w : sw) res.warnings.push_back(a.edges + ": " + w);
      user.chains = &user_chains;
    } else {
      user_mask = cs::read_edge_image(a.edges, p.width, p.height, a.max_megapixels * 1e6);
      user.mask = &user_mask;
    }
  }
  strokes::StrokeSet stroke_set;
  if ((a.channel == "chroma" || a.channel == "saturation") && p.color_channels() != 3)
    throw InputError(in + ": the photo is grey: it has no " + a.channel + " to enhance; use --channel luminance (or grey)");
  if (!a.strokes.empty()) {
    stroke_set = strokes::read_strokes(a.strokes, p.width, p.height, a.max_megapixels * 1e6);
    for (const auto& w : stroke_set.warnings) res.warnings.push_back(w);
  }
  const bool want_measures = a.measures || !a.compare.empty();
  std::vector<Method> methods;
  methods = {job.method};
  for (Method m : job.compare)
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
  const bool want_cornsweet = std::find(methods.begin(), methods.end(), Method::Cornsweet) != methods.end();
  // the Cornsweet pipeline also gives the edges and curves the measures use
  cs::Options run = o;
  if (!want_cornsweet) run.surface.lambda = 0;  // edges and curves only
  cs::Result r;
  std::vector<cs::EdgeNetwork> skeletons;  // --strokes: the edge strokes' skeletons, for --debug
  try {
    if (!a.strokes.empty() || a.channel != "luminance") {
      strokes::Options so;
      so.cornsweet = run;
      so.edges.min_contrast = a.stroke_contrast;
      so.channel = *strokes::parse_channel(a.channel);
      strokes::Result sr = a.strokes.empty() ? strokes::enhance_detected(p, so) : strokes::enhance(p, stroke_set, so);
      if (!a.shading_curves.empty())  // (atomic; lambda 0 or no curve: InputError saying so)
        shading::write_drawing(strokes::shading_curves(sr, p.width, p.height), a.shading_curves);
      r = std::move(sr.r);
      skeletons = std::move(sr.skeletons);
    } else {
      r = cs::enhance(p, run, user);
    }
  } catch (const ArgumentError&) {
    throw;
  } catch (const Error& e) {
    // a stage (offset/'s Solution 1, ...) refused what the previous one made
    // of this photo: say which photo, and what to try
    if (!a.strokes.empty())
      throw InputError(in + ": the Cornsweet pipeline failed on the edges of " + a.strokes + ": " + e.what() +
                       " (try moving the strokes, or --stroke-contrast; please report it with the photo and strokes)");
    throw InputError(in + ": the Cornsweet pipeline failed on its edges: " + e.what() +
                     " (try --min-length, --edge-low / --edge-high or --edges; please report it with the photo)");
  }
  for (const auto& w : r.warnings) res.warnings.push_back(in + ": " + w);
  const double reach = baseline_extent(job.sigma, p.width, p.height);
  std::vector<std::pair<Method, photo::Photo>> outputs;
  std::ostringstream report;
  cs::SideMap sides;
  if (want_measures) sides = cs::side_map(r.curves.curves, r.network, p.width, p.height);
  for (Method m : methods) {
    photo::Photo img;
    if (m == Method::Cornsweet) {
      img = std::move(r.output);  // (methods are distinct: taken once)
      if (a.filter != "none") img = strokes::artistic_filter(img, *strokes::parse_filter(a.filter));
    } else {
      const cs::Plane D = method_depth(m, r.image, reach, a.lambda);
      img = cs::apply_log_gain(p, r.image, D);
    }
    if (want_measures) {
      const cs::Measures ms = cs::measure(p, r.image, img, r.curves.curves, sides, reach);
      report << "surf2d cornsweet: " << in << ": " << measures_text(method_name(m), ms) << "\n";
    }
    outputs.push_back({m, std::move(img)});
  }
  if (a.times) {
    report << "surf2d cornsweet: " << in << ": stage times (ms):";
    for (const auto& [name, ms] : r.times.list()) report << " " << name << " " << fmt(ms, 4);
    report << " total " << fmt(r.times.total(), 5) << "\n";
  }
  const photo::Photo* chosen = nullptr;
  for (const auto& [m, img] : outputs)
    if (m == job.method) chosen = &img;
  photo::WriteOptions wo;
  wo.bit_depth = a.bit_depth;
  wo.jpeg_quality = a.quality;
  wo.keep_metadata = !a.strip_metadata;
  Warnings ww;
  if (is_stdio(out)) {  // a pipeline: --format's encoding (PNG by default) on standard output
    const photo::Format f = a.format.empty() ? photo::Format::Png : *photo::format_from_extension("x." + a.format);
    const std::vector<std::uint8_t> encoded = photo::encode_photo(*chosen, f, wo, &ww);
    write_stdout(std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
    for (const auto& w : ww) res.warnings.push_back("<stdout>: " + w);
  } else {
    photo::write_photo(*chosen, out, wo, &ww);
    for (const auto& w : ww) res.warnings.push_back(out + ": " + w);
  }
  if (!a.plot.empty()) {
    const bool row = a.row >= 0;
    const int index = row ? a.row : a.column;
    std::vector<cs::PlotSeries> series;
    series.push_back({"input", "#2ca02c", cs::scanline(r.image.Y, row, index)});
    for (const auto& [m, img] : outputs) series.push_back({method_name(m), method_color(m), cs::scanline(cs::linearize(img).Y, row, index)});
    const std::string title = fs::path(in).filename().string() + ": luminance along " + (row ? "row " : "column ") +
                              std::to_string(index) + " (lambda " + fmt(a.lambda) + ")";
    write_bytes_atomic(a.plot, cs::scanline_svg(series, title, row ? "column (pixels)" : "row (pixels)"));
  }
  if (!a.debug.empty()) cs::write_debug(a.debug, p, r);
  if (!a.debug.empty() && !a.strokes.empty()) strokes::write_stroke_debug(a.debug, p, stroke_set, skeletons, r.network);
  res.report = report.str();
  return res;
}

bool image_name(const fs::path& p) { return photo::format_from_extension(p).has_value(); }

int run_batch(const Args& a, const Job& job) {
  const fs::path in(a.input), out(a.output);
  std::error_code ec;
  if (!a.plot.empty()) throw ArgumentError("--plot: not in batch mode (it plots one image); run it on one file");
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw ArgumentError("-o " + a.output + ": the input is a directory, so -o must be a directory too");
  if (!fs::exists(out, ec)) {
    if (!fs::create_directory(out, ec))
      throw IoError("-o " + a.output + ": cannot create the output directory (" + ec.message() + ")");
  }
  if (fs::equivalent(in, out, ec) && a.suffix.empty())
    throw ArgumentError("-o " + a.output + ": the same directory as the input; the outputs would replace the "
                        "originals. Give another directory, or --suffix (e.g. --suffix _cs)");
  std::vector<fs::path> images, skipped;
  for (const auto& e : fs::directory_iterator(in, ec)) {
    if (e.is_directory(ec)) {
      skipped.push_back(e.path().filename().string() + "/");
      continue;
    }
    (image_name(e.path()) ? images : skipped).push_back(e.path());
  }
  if (ec) throw IoError(a.input + ": cannot list the directory (" + ec.message() + ")");
  std::sort(images.begin(), images.end());
  std::sort(skipped.begin(), skipped.end());
  if (!skipped.empty()) {
    std::string list;
    for (std::size_t k = 0; k < skipped.size() && k < 8; ++k) list += (k ? ", " : "") + skipped[k].filename().string();
    if (skipped.size() > 8) list += ", ...";
    if (!a.quiet)
      std::cerr << "surf2d cornsweet: skipping " << skipped.size()
                << (skipped.size() == 1 ? " entry that is not a .png / .jpg / .tif image"
                                        : " entries that are not .png / .jpg / .tif images")
                << " (subdirectories are not entered): " << list << "\n";
  }
  if (images.empty()) throw InputError(a.input + ": no .png, .jpg or .tif images in the directory");
  Progress progress("surf2d cornsweet", "images", static_cast<long long>(images.size()),
                    a.quiet ? Progress::Mode::Quiet : Progress::Mode::Auto);
  std::mutex mutex;
  std::vector<std::pair<std::string, std::string>> failures;
  std::vector<std::string> reports(images.size());  // in the images' order, whichever finishes first
  const int jobs = a.jobs > 0 ? a.jobs : std::min(2, tbb::this_task_arena::max_concurrency());
  // one image a task, `jobs` at once (core/parallel.h: an arena of that many threads)
  for_each_index(
      std::max(1, jobs), images.size(), std::size_t{1},
      [&](std::size_t k) {
        const fs::path& src = images[k];
        fs::path dst = out / (src.stem().string() + a.suffix +
                              (a.format.empty() ? src.extension().string() : "." + a.format));
        bool failed = false;
        try {
          Args one = a;
          if (!a.debug.empty()) one.debug = (fs::path(a.debug) / src.stem()).string();
          Job j = job;
          j.a = &one;
          j.concurrent = std::min<int>(jobs, static_cast<int>(images.size()));
          Outcome o = process(src.string(), dst.string(), j);
          std::lock_guard<std::mutex> lock(mutex);
          for (const auto& w : o.warnings) progress.note("surf2d: warning: " + w);
          reports[k] = o.report;
        } catch (const std::exception& e) {
          failed = true;
          // (most messages start with the file's name already)
          std::string why = e.what();
          const std::string name = src.string() + ":";
          if (why.compare(0, name.size(), name) == 0)
            why.erase(0, why.size() > name.size() && why[name.size()] == ' ' ? name.size() + 1 : name.size());
          std::lock_guard<std::mutex> lock(mutex);
          failures.push_back({src.string(), why});
          progress.note("surf2d: error: " + src.string() + ": " + why);
        }
        progress.step(failed);
      },
      Chunks::Grain);
  progress.finish();
  for (const auto& r : reports) std::cout << r;  // (empty for failed images)
  if (!failures.empty()) {
    std::sort(failures.begin(), failures.end());
    std::cerr << "surf2d cornsweet: " << failures.size() << " of " << images.size() << " image(s) failed:\n";
    for (const auto& [f, why] : failures) std::cerr << "  " << f << ": " << why << "\n";
    return 1;
  }
  if (!a.quiet)
    std::cerr << "surf2d cornsweet: " << images.size() << " image(s) -> " << a.output << "\n";
  return 0;
}

CommandRegistration reg{{
    "cornsweet",
    "Selective contrast enhancement of photographs with Cornsweet surfaces (chapter 7), or a baseline",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<Args>();
      sub.add_option("input", a->input, "photograph (.png, .jpg, .tif; - for standard input), or a directory of them (batch mode)")->required();
      sub.add_option("-o,--output", a->output, "output image (format from the extension; - for standard output, as --format or PNG), or a directory in batch mode")
          ->required();
      sub.add_option("--lambda", a->lambda, "enhancement magnitude (default 1: the gain at the edge is 1 + lambda)")
          ->check(number_range(0.0, 100.0));
      sub.add_option("--sigma", a->sigma, "profile extent in pixels, or inf (default: as far as the shapes allow)");
      sub.add_option("--weight", a->weight, "NURBS weight w of the profile (default 0.8, Cornsweet-like)")
          ->check(number_range(0.01, 100.0));
      sub.add_option("--edges", a->edges, "auto (detected), a binary edge image the size of the photo, or an SVG of paths (its page mapped onto the photo)");
      sub.add_option("--threshold-extent", a->threshold_extent,
                     "Solution 1 step 3: neighbouring extents differ by at most this many pixels (default 15)")
          ->check(number_range(0.0, 1e6));
      sub.add_option("--border-margin", a->border_margin,
                     "pixels beyond the photo's border into which edges that leave it go on and profiles reach "
                     "(default: sigma, at most a quarter of the photo's larger side; 0: profiles end at the border)")
          ->check(number_range(0.0, 1e6));
      sub.add_option("--threshold-height", a->threshold_height,
                     "neighbouring gains differ by at most this (default 13%)");
      sub.add_option("--method", a->method, "cornsweet (default), unsharp, trentacoste or local-laplacian")
          ->check(one_of({"cornsweet", "unsharp", "trentacoste", "local-laplacian"}));
      sub.add_option("--compare", a->compare,
                     "also run these methods (comma-separated; no value: all four): their measures and scan lines, -o "
                     "is --method's image")
          ->expected(0, 1)
          ->default_str("all");
      sub.add_flag("--measures", a->measures, "print clipping, contrast gain across the edges and halo");
      sub.add_option("--plot", a->plot, "write a scan-line plot (SVG) of input and output luminance");
      auto* row = sub.add_option("--row", a->row, "the plot's row")->check(integer_range(0, INT_MAX));
      auto* col = sub.add_option("--column", a->column, "the plot's column")->check(integer_range(0, INT_MAX));
      row->excludes(col);
      sub.add_option("--debug", a->debug, "write edges, curves, meshes (SVG), textureness and D into this directory");
      sub.add_flag("--times", a->times, "print the time of every stage");
      add_threads_option(sub, a->threads);
      sub.add_option("--jobs", a->jobs, "batch mode: images processed at once (default 2)")->check(integer_range(1, 256));
      sub.add_option("--quality", a->quality, "JPEG quality 1..100 (default 95)")->check(integer_range(1, 100));
      sub.add_option("--bit-depth", a->bit_depth, "8 or 16 (default: the input's; JPEG is always 8)")
          ->check(one_of({"8", "16"}));
      sub.add_flag("--strip-metadata", a->strip_metadata, "do not copy the ICC profile and EXIF / XMP / IPTC");
      sub.add_option("--max-megapixels", a->max_megapixels, "refuse larger images (default 100)")
          ->check(number_range(0.001, 1e6));
      sub.add_option("--edge-low", a->edge_low, "edge detector: Canny low threshold, a CIELAB step (default 3)")
          ->check(number_range(0.01, 100.0));
      sub.add_option("--edge-high", a->edge_high, "edge detector: Canny high threshold, a CIELAB step (default 8)")
          ->check(number_range(0.01, 100.0));
      sub.add_option("--min-length", a->min_length, "edge detector: shortest chain kept, pixels (default 40)")
          ->check(integer_range(2, 1000000));
      sub.add_flag("--no-textureness", a->no_texture, "T = 1 (no visual-masking boost)");
      sub.add_flag("--image-range", a->image_range,
                   "keep luminance within the input's own [Y_min, Y_max] (default: the format's range)");
      sub.add_option("--format", a->format, "batch mode and -o -: the output format (png, jpg, tif)")
          ->check(one_of({"png", "jpg", "jpeg", "tif", "tiff"}));
      sub.add_option("--suffix", a->suffix, "batch mode: appended to each output's name (e.g. _cs)");
      sub.add_option("--strokes", a->strokes,
                     "chapter 8: the edges, barriers and texture you paint (STROKES.svg, or a picture of the photo's "
                     "size in green edge / red barrier / white or blue texture on black; docs/strokes.md)");
      sub.add_option("--channel", a->channel,
                     "luminance (default), grey, rgb (with --strokes: a halo colour per edge), chroma or saturation")
          ->check(one_of({"luminance", "grey", "gray", "rgb", "chroma", "saturation"}));
      sub.add_option("--shading-curves", a->shading_curves,
                     "with --strokes: also write the snapped, fitted edges as shading curves (a drawing .json, height "
                     "20 L* on the brighter side; edit with surf2d view FILE --over PHOTO, apply with surf2d shade "
                     "FILE --over PHOTO; docs/strokes.md)");
      sub.add_option("--stroke-contrast", a->stroke_contrast,
                     "with --strokes: an edge stroke over a smaller step (CIELAB units) is over no edge (default 3)")
          ->check(number_range(0.0, 1000.0));
      sub.add_option("--filter", a->filter,
                     "an artistic filter on the result, to mask an extreme --lambda (section 8.2.3): none, "
                     "stylization, pencil, pencil-colour, oil, detail")
          ->check(one_of({"none", "stylization", "pencil", "pencil-colour", "oil", "detail"}));
      sub.add_flag("-q,--quiet", a->quiet, "no progress bar or summary (errors and warnings still shown)");
      return [a] {
        const std::optional<Method> method = parse_method(a->method);
        Job job{a.get(), *method, parse_sigma(a->sigma), parse_fraction(a->threshold_height, "--threshold-height"), {}};
        if (a->compare == "all") {
          job.compare = {Method::Cornsweet, Method::Unsharp, Method::Trentacoste, Method::LocalLaplacian};
        } else if (!a->compare.empty()) {
          std::stringstream list(a->compare);
          std::string item;
          while (std::getline(list, item, ',')) {
            const auto m = parse_method(item);
            if (!m)
              throw ArgumentError("--compare: unknown method '" + item +
                                  "'; use cornsweet, unsharp, trentacoste, local-laplacian (comma-separated) or no value for all");
            job.compare.push_back(*m);
          }
        }
        if (!a->strokes.empty() && a->edges != "auto")
          throw ArgumentError("--strokes and --edges: give one of them (edge strokes pick the edges themselves)");
        // Inputs named by an option: a missing file names the option too (bad input, exit 1).
        for (const auto& [opt, path] : {std::pair<std::string, std::string>{"--strokes", a->strokes},
                                        {"--edges", a->edges == "auto" ? std::string() : a->edges}}) {
          std::error_code ec;
          if (!path.empty() && !fs::exists(path, ec)) throw IoError(opt + " " + path + ": no such file");
        }
        if (a->channel != "luminance" && job.method != Method::Cornsweet)
          throw ArgumentError("--channel " + a->channel + ": only with --method cornsweet");
        if (!a->strokes.empty() && job.method != Method::Cornsweet)
          throw ArgumentError("--strokes: only with --method cornsweet (the baselines have no edges to pick)");
        if (!a->shading_curves.empty() && a->strokes.empty())
          throw ArgumentError("--shading-curves: only with --strokes (the edges the strokes pick)");
        if (!a->strokes.empty() && fs::is_directory(a->input))
          throw ArgumentError("--strokes: not in batch mode (strokes are painted for one photo); run it on one file");
        if (a->edge_low > a->edge_high)
          throw ArgumentError("--edge-low " + fmt(a->edge_low) + " is above --edge-high " + fmt(a->edge_high));
        if (!a->plot.empty() && a->row < 0 && a->column < 0)
          throw ArgumentError("--plot " + a->plot + ": give the scan line with --row R or --column C");
        if (a->plot.empty() && (a->row >= 0 || a->column >= 0))
          throw ArgumentError("--row / --column: only used with --plot FILE.svg");
        // --threads K is the whole process's (batch mode: all --jobs together);
        // each image's pipeline runs with cornsweet::Options::threads = K too.
        std::unique_ptr<tbb::global_control> limit;
        if (a->threads > 0)
          limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, a->threads);
        std::error_code ec;
        if (!is_stdio(a->input) && !fs::exists(a->input, ec)) throw IoError(a->input + ": no such file or directory");
        if (fs::is_directory(a->input, ec)) return run_batch(*a, job);
        if (is_stdio(a->output) && !a->plot.empty() && is_stdio(a->plot))
          throw ArgumentError("--plot -: standard output already carries the image (-o -); give --plot a file");
        if (!is_stdio(a->output) && !photo::format_from_extension(a->output))
          throw ArgumentError("-o " + a->output + ": unknown image extension; use .png, .jpg / .jpeg or .tif / .tiff "
                              "(or -o - with --format for standard output)");
        if (!is_stdio(a->output) && !a->format.empty())
          throw ArgumentError("--format " + a->format + ": only in batch mode or with -o - (for one file the extension of -o "
                              "gives the format)");
        check_output_path(a->output, "-o");
        if (same_file(a->input, a->output))
          throw ArgumentError("-o " + a->output + ": would overwrite the input; write to another file");
        if (!a->plot.empty()) check_output_path(a->plot, "--plot");
        const Outcome o = process(a->input, a->output, job);
        warn_all(o.warnings);
        // with -o - standard output carries the image: the report goes to standard error
        (is_stdio(a->output) ? std::cerr : std::cout) << o.report;
        if (!a->quiet)
          std::cerr << "surf2d cornsweet: " << input_name(a->input) << " -> "
                    << (is_stdio(a->output) ? std::string("<stdout>") : a->output) << " (" << a->method << ")\n";
        return 0;
      };
    },
    "reduce the photo (or --max-megapixels refuses it before reading), or lower --jobs in batch mode"}};

}  // namespace
}  // namespace surf2d::app
