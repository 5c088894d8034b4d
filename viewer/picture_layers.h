#pragma once
// The document modes' pictures as OpenGL textures, drawn under the overlay:
// the shading mode's picture 1:1 with the framebuffer (PictureLayer) and the
// Cornsweet mode's photo through the camera (PhotoLayer). Both need a
// current GL context (viewer/window.h) for their whole life.
#include <cstdint>
#include <vector>

#include "gradmesh/image.h"
#include "photo/photo.h"
#include "shading/raster.h"
#include "viewer/camera.h"

namespace surf2d::viewer {

/// A texture with the program that draws it (the shaders `name`).
class TextureLayer {
 public:
  TextureLayer(const TextureLayer&) = delete;
  TextureLayer& operator=(const TextureLayer&) = delete;

 protected:
  /// `min_filter`: GL_NEAREST or GL_LINEAR; `what` names it in GL errors.
  TextureLayer(const char* name, const char* vertex, const char* fragment, int min_filter, const char* what);
  ~TextureLayer();
  /// Binds the program and the texture (unit 0, sampler `sampler`).
  void use(const char* sampler) const;
  /// Draws `vertices` vertices of the (attribute-less) vertex array.
  void draw_vertices(int vertices) const;

  unsigned program_ = 0, vao_ = 0, texture_ = 0;
  int width_ = 0, height_ = 0;
};

/// The shaded picture drawn 1:1 over the framebuffer.
class PictureLayer : public TextureLayer {
 public:
  PictureLayer();
  /// Uploads the rectangle `w` of `image` (all of it when the size changed).
  /// Returns the pixels uploaded.
  long long upload(const Image& image, shading::Window w);
  void draw(int fb_height) const;

 private:
  std::vector<std::uint8_t> rows_;
};

/// The photo (before or after, with the strokes tinted) drawn through the
/// camera's view.
class PhotoLayer : public TextureLayer {
 public:
  PhotoLayer();
  /// Uploads `p` (any channel count; 8-bit display) with the strokes tinted
  /// (`roles`: per pixel BrushRole + 1, 0 for none).
  void upload(const photo::Photo& p, const std::vector<std::uint8_t>* roles);
  void draw(const View& v) const;

 private:
  std::vector<std::uint8_t> rgba_;
};

}  // namespace surf2d::viewer
