#include "cornsweet/cornsweet.h"

#include <time.h>

#include <chrono>

#include "core/parallel.h"

namespace surf2d::cornsweet {
namespace {

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

}  // namespace

StageClock::StageClock(std::array<double, 12>* cpu)
    : cpu_(cpu), t_(std::chrono::steady_clock::now()), c_(cpu_ms()) {}

double StageClock::lap(int index) {
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t_).count();
  t_ = now;
  const double c = cpu_ms();
  (*cpu_)[static_cast<std::size_t>(index)] += c - c_;
  c_ = c;
  return ms;
}

double StageTimes::total_cpu() const {
  double s = 0;
  for (double c : cpu) s += c;
  return s;
}

std::vector<std::pair<std::string, double>> StageTimes::list() const {
  return {{"linearize", linearize}, {"edges", edges},       {"link", link},         {"fit", fit},
          {"textureness", textureness}, {"signs", signs},   {"solution1", solution1}, {"heights", heights},
          {"tessellate", tessellate}, {"render", render},   {"finish", finish},     {"output", output}};
}

namespace {

Result run_stages(const photo::Photo& input, const Options& o, const UserEdges& user) {
  const int threads = o.threads;
  Result r;
  StageClock clock(&r.times.cpu);
  r.image = linearize(input, threads);
  r.times.linearize = clock.lap(0);
  const int W = input.width, H = input.height;
  if (user.chains) {
    r.network = *user.chains;
    r.network.width = W;
    r.network.height = H;
    r.edges = rasterize_chains(r.network);
    r.times.edges = clock.lap(1);
  } else {
    if (user.mask) {
      r.edges = *user.mask;
    } else if (r.image.grey) {
      r.edges = detect_edges(r.image.lstar, o.edges, nullptr, nullptr, threads);
    } else {
      Plane a, b;
      lab_opponents(r.image, a, b, threads);
      r.edges = detect_edges(r.image.lstar, o.edges, &a, &b, threads);
    }
    if (user.mask && (r.edges.width != W || r.edges.height != H))
      throw ArgumentError("cornsweet: the edge image is " + std::to_string(r.edges.width) + " x " +
                          std::to_string(r.edges.height) + ", the photo " + std::to_string(W) + " x " +
                          std::to_string(H));
    r.times.edges = clock.lap(1);
    LinkOptions lo = o.link;
    lo.min_length = o.edges.min_length;
    r.network = link_edges(r.edges, lo);
    r.edges = rasterize_chains(r.network);  // the edges that remain after linking and pruning
    r.times.link = clock.lap(2);
  }
  r.curves = fit_network(r.network, o.fit, threads);
  // (curves dropped by the crossing repair are counted in r.curves.dropped,
  // reported by --debug: a detail of the detector, not a problem of the photo)
  r.times.fit = clock.lap(3);
  r.output = input;  // (the output step changes it in place)
  if (r.curves.curves.empty() || o.surface.lambda == 0) {
    r.depth.D = Plane(W, H);
    r.depth.coverage = Plane(W, H);
    r.depth.owner.assign(std::size_t(W) * H, -1);
    if (r.curves.curves.empty()) r.warnings.push_back("no edges to enhance: the output equals the input");
    return r;
  }
  if (o.surface.use_textureness) r.texture = textureness(r.image.L, o.texture, threads);
  r.times.textureness = clock.lap(4);
  const Signs signs = decide_signs(r.curves.curves, r.image.L, o.surface, threads);
  r.drawing = make_drawing(r.curves.curves, signs, W, H, o.surface);
  r.times.signs = clock.lap(5);
  r.meshes = control_meshes(r.drawing, o.surface, threads);
  for (const auto& w : r.meshes.warnings) r.warnings.push_back("control meshes: " + w);
  r.times.solution1 = clock.lap(6);
  const Headroom room = headroom(r.image, o.surface.image_range, threads);
  r.surfaces = make_surfaces(r.meshes, r.texture, room, o.surface, threads);
  r.times.heights = clock.lap(7);
  const SurfaceMesh mesh = tessellate(r.surfaces, kTessellationStep, threads);
  r.times.tessellate = clock.lap(8);
  r.depth = render_depth(mesh, W, H, threads);
  r.times.render = clock.lap(9);
  const SideMap sides = side_map(r.curves.curves, r.network, W, H, threads);
  r.stats = finish_depth(r.depth, sides, r.surfaces, r.edges, room, o.apply, threads);
  r.times.finish = clock.lap(10);
  apply_log_gain_in_place(r.output, r.image, r.depth.D, threads);  // (r.output is the input's copy)
  r.times.output = clock.lap(11);
  return r;
}

}  // namespace

Result enhance(const photo::Photo& input, const Options& o, const UserEdges& user) {
  check_threads(o.threads, "cornsweet::Options::threads");
  return with_threads(o.threads, [&] { return run_stages(input, o, user); });
}

}  // namespace surf2d::cornsweet
