// The shading mode over a photograph (shading_session.h, open_over()): the
// scene at the photo's pixels on the drawing with a neutral ground, the
// photo with the shading applied as `surf2d shade --over` applies it
// (strokes/shade_photo.h), and saves that keep the drawing's own ground.
#include <utility>

#include "core/errors.h"
#include "photo/io.h"
#include "viewer/shading_session.h"

namespace surf2d::viewer {

struct ShadingSession::Over {
  photo::Photo photo;
  struct Ground {
    std::optional<Color3> background;
    std::vector<std::pair<Color3, double>> fills;  ///< per region: fill, opacity
  };
  std::vector<Ground> ground;  ///< per layer, as read
  strokes::ShadeOverResult result;
  bool rendered = false;
};

void ShadingSession::open_over(const std::filesystem::path& drawing, const std::filesystem::path& photo_path,
                               const shading::SceneOptions& options) {
  auto o = std::make_shared<Over>();
  o->photo = photo::read_photo(photo_path);
  photo::apply_orientation(o->photo);
  Warnings warnings;
  shading::ShadingDrawing d = read_any_drawing(drawing, warnings);
  for (const shading::Layer& l : d.layers) {
    Over::Ground g;
    g.background = l.background;
    for (const shading::Region& r : l.regions) g.fills.push_back({r.fill, r.opacity});
    o->ground.push_back(std::move(g));
  }
  for (auto& w : strokes::prepare_over(d)) warnings.push_back(std::move(w));
  auto scene = std::make_unique<shading::Scene>(std::move(d), options);
  const int W = o->photo.width, H = o->photo.height;
  scene->set_view(View{0, 0, double(W), double(H)}, W, H);
  adopt(std::move(scene), drawing, has_svg_extension(drawing), std::move(warnings));
  over_ = std::move(o);
}

void ShadingSession::render_over() {
  over_->result = strokes::apply_over(over_->photo, *scene_);
  over_->rendered = true;
}

const strokes::ShadeOverResult& ShadingSession::over_result() const {
  if (!over_) throw ArgumentError("the drawing is not shown over a photograph (open it with --over PHOTO)");
  if (!over_->rendered) throw ArgumentError("over_result: render() first");
  return over_->result;
}

void ShadingSession::save_result(const std::string& path) const {
  if (path.empty()) throw ArgumentError("save_result: give the picture's path (.png, .jpg or .tif)");
  if (!photo::format_from_extension(path))
    throw ArgumentError("save_result " + path + ": unknown image extension; use .png, .jpg or .tif");
  photo::write_photo(over_result().image, path);
}

shading::ShadingDrawing ShadingSession::drawing_as_read() const {
  shading::ShadingDrawing d = drawing();
  for (std::size_t l = 0; l < d.layers.size() && l < over_->ground.size(); ++l) {
    const Over::Ground& g = over_->ground[l];
    d.layers[l].background = g.background;
    for (std::size_t r = 0; r < d.layers[l].regions.size() && r < g.fills.size(); ++r)
      d.layers[l].regions[r].fill = g.fills[r].first, d.layers[l].regions[r].opacity = g.fills[r].second;
  }
  return d;
}

}  // namespace surf2d::viewer
