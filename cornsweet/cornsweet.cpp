#include "cornsweet/cornsweet.h"

#include <chrono>

namespace surf2d::cornsweet {
namespace {

class Clock {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - t_).count();
    t_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point t_ = std::chrono::steady_clock::now();
};

}  // namespace

std::vector<std::pair<std::string, double>> StageTimes::list() const {
  return {{"linearize", linearize}, {"edges", edges},       {"link", link},         {"fit", fit},
          {"textureness", textureness}, {"signs", signs},   {"solution1", solution1}, {"heights", heights},
          {"tessellate", tessellate}, {"render", render},   {"finish", finish},     {"output", output}};
}

Result enhance(const photo::Photo& input, const Options& o, const UserEdges& user) {
  Result r;
  Clock clock;
  r.image = linearize(input);
  r.times.linearize = clock.lap();
  const int W = input.width, H = input.height;
  if (user.chains) {
    r.network = *user.chains;
    r.network.width = W;
    r.network.height = H;
    r.edges = rasterize_chains(r.network);
    r.times.edges = clock.lap();
  } else {
    r.edges = user.mask ? *user.mask : detect_edges(r.image.lstar, o.edges);
    if (user.mask && (r.edges.width != W || r.edges.height != H))
      throw ArgumentError("cornsweet: the edge image is " + std::to_string(r.edges.width) + " x " +
                          std::to_string(r.edges.height) + ", the photo " + std::to_string(W) + " x " +
                          std::to_string(H));
    r.times.edges = clock.lap();
    LinkOptions lo = o.link;
    lo.min_length = o.edges.min_length;
    r.network = link_edges(r.edges, lo);
    r.edges = rasterize_chains(r.network);  // the edges that remain after linking and pruning
    r.times.link = clock.lap();
  }
  r.curves = fit_network(r.network, o.fit, o.parallel);
  if (r.curves.dropped > 0)
    r.warnings.push_back(std::to_string(r.curves.dropped) +
                         " edge curve(s) were dropped: their crossings with other curves could not be removed");
  r.times.fit = clock.lap();
  r.output = input;
  if (r.curves.curves.empty() || o.surface.lambda == 0) {
    r.depth.D = Plane(W, H);
    r.depth.coverage = Plane(W, H);
    r.depth.owner.assign(std::size_t(W) * H, -1);
    if (r.curves.curves.empty()) r.warnings.push_back("no edges to enhance: the output equals the input");
    return r;
  }
  if (o.surface.use_textureness) r.texture = textureness(r.image.L, o.texture, o.parallel);
  r.times.textureness = clock.lap();
  const Signs signs = decide_signs(r.curves.curves, r.image.L, o.surface);
  r.drawing = make_drawing(r.curves.curves, signs, W, H, o.surface);
  r.times.signs = clock.lap();
  r.meshes = control_meshes(r.drawing, o.surface);
  for (const auto& w : r.meshes.warnings) r.warnings.push_back("control meshes: " + w);
  r.times.solution1 = clock.lap();
  const Headroom room = headroom(r.image, o.surface.image_range);
  r.surfaces = make_surfaces(r.meshes, r.texture, room, o.surface);
  r.times.heights = clock.lap();
  const SurfaceMesh mesh = tessellate(r.surfaces);
  r.times.tessellate = clock.lap();
  r.depth = render_depth(mesh, W, H, o.threads);
  r.times.render = clock.lap();
  const SideMap sides = side_map(r.curves.curves, r.network, W, H, o.parallel);
  r.stats = finish_depth(r.depth, sides, r.surfaces, r.edges, room, o.apply);
  r.times.finish = clock.lap();
  r.output = apply_log_gain(input, r.image, r.depth.D);
  r.times.output = clock.lap();
  return r;
}

}  // namespace surf2d::cornsweet
