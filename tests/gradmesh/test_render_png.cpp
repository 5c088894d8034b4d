// render_png() / rasterize_scanlines(): the rasteriser's tiles written
// straight into PNG scanlines give byte for byte the PNG of the float image
// (encode_png(render(...))), for 8 and 16 bits, serial and parallel, any tile
// size, views that leave pixels (and whole tiles) uncovered.
#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "core/errors.h"
#include "gradmesh/png.h"
#include "gradmesh/rasterize.h"
#include "gradmesh/render.h"
#include "subdivide/refine.h"
#include "tests/meshes/meshes.h"

namespace surf2d {
namespace {

struct Named {
  std::string name;
  Mesh mesh;
};

std::vector<Named> meshes() {
  std::mt19937 rng(7);
  auto color = [&](int, int) { return test::random_color(rng); };
  std::vector<Named> out;
  out.push_back({"grid", test::grid(4, 3, color, 10.0)});
  out.push_back({"irregular_disc", test::irregular_disc()});
  out.push_back({"creased_grid", test::creased_grid(5, 4, 7, true)});
  Mesh holes = test::random_grid_mesh(rng, 5, 4);
  if (holes.num_faces() > 0) out.push_back({"random_grid", holes});
  return out;
}

TEST(RenderPng, SameBytesAsEncodingTheRenderedImage) {
  int compared = 0;
  for (const Named& c : meshes()) {
    for (Scheme scheme : {Scheme::Ternary, Scheme::CatmullClark}) {
      for (int levels : {kAutoLevels, 3}) {
        for (int depth : {8, 16}) {
          for (int threads : {1, 0}) {
            RenderOptions o;
            o.refine.scheme = scheme;
            o.refine.levels = levels;
            o.refine.threads = threads;
            o.width = 97;  // odd, not a multiple of the tile size
            o.height = 71;
            const View v = default_view(c.mesh);
            // Zoomed out and off centre: uncovered rows, columns and tiles.
            const double w = v.x1 - v.x0, h = v.y1 - v.y0;
            o.view = View{v.x0 - 0.3 * w, v.y0 - 0.1 * h, v.x1 + 0.6 * w, v.y1 + 0.2 * h};
            const std::vector<unsigned char> direct = render_png(c.mesh, o, depth, 1);
            const std::vector<unsigned char> via_image = encode_png(render(c.mesh, o), depth, 1);
            EXPECT_EQ(direct, via_image) << c.name << " " << to_string(scheme) << " levels " << levels << " depth "
                                         << depth << " threads " << threads;
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GE(compared, 48);
}

// render_into() writes every pixel of a kept image (one pre-filled with
// garbage gives render()'s bits, for both paths: adaptive and uniform, with
// the view leaving rows and tiles uncovered) and replaces one of another size.
TEST(RenderInto, AKeptImageFilledWithGarbageGetsRendersBits) {
  int compared = 0;
  for (const Named& c : meshes()) {
    for (bool adaptive : {true, false}) {
      for (int threads : {1, 0}) {
        RenderOptions o;
        o.adaptive = adaptive;
        o.refine.scheme = Scheme::CatmullClark;
        o.refine.threads = threads;
        o.width = 97;
        o.height = 71;
        const View v = default_view(c.mesh);
        const double w = v.x1 - v.x0, h = v.y1 - v.y0;
        o.view = View{v.x0 - 0.3 * w, v.y0 - 0.1 * h, v.x1 + 0.6 * w, v.y1 + 0.2 * h};
        const Image fresh = render(c.mesh, o);
        Image kept(97, 71);
        for (std::size_t i = 0; i < kept.pixels.size(); ++i) kept.pixels[i] = (i % 3 == 0) ? 7.0f : -0.0f;
        const float* memory = kept.pixels.data();
        render_into(c.mesh, Edits{}, o, kept);
        EXPECT_EQ(kept.pixels.data(), memory) << c.name << ": the kept image's memory was not reused";
        EXPECT_TRUE(kept.pixels == fresh.pixels) << c.name << " adaptive " << adaptive << " threads " << threads;
        Image other(5, 3);
        render_into(c.mesh, Edits{}, o, other);
        EXPECT_EQ(other.width, 97);
        EXPECT_EQ(other.height, 71);
        EXPECT_TRUE(other.pixels == fresh.pixels) << c.name;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 16);
}

TEST(RenderPng, DecodesToTheRenderedPixels) {
  const Mesh m = test::irregular_disc();
  RenderOptions o;
  o.width = 120;
  const Image img = render(m, o);
  for (int depth : {8, 16}) {
    const std::vector<unsigned char> png = render_png(m, o, depth);
    int got_depth = 0;
    const Image back = decode_png(png.data(), png.size(), "render_png", &got_depth);
    EXPECT_EQ(got_depth, depth);
    ASSERT_EQ(back.pixels.size(), img.pixels.size());
    size_t differ = 0, covered = 0;
    for (size_t i = 0; i < img.pixels.size(); ++i) {
      if (depth == 8) differ += to_u8(back.pixels[i]) != to_u8(img.pixels[i]);
      else differ += to_u16(back.pixels[i]) != to_u16(img.pixels[i]);
      covered += (i % 4 == 3) && img.pixels[i] > 0;
    }
    EXPECT_EQ(differ, 0u) << depth;
    EXPECT_GT(covered, img.pixels.size() / 4 / 4) << "the picture is not mostly empty";
  }
}

TEST(RenderPng, ScanlinesOfAnyTileSizeMatchTheImage) {
  const Mesh m = test::creased_grid(5, 4, 7, true);
  RefineOptions ro;
  ro.levels = 3;
  const RefinedMesh r = refine(m, ro);
  for (int tile : {8, 16, 64}) {
    RasterOptions o;
    o.view = default_view(m);
    o.width = 83, o.height = 59, o.tile_size = tile;
    for (int depth : {8, 16}) {
      PngScanlines rows = rasterize_scanlines(r, o, depth);
      EXPECT_EQ(encode_png(std::move(rows)), encode_png(rasterize(r, o), depth)) << tile << " " << depth;
    }
  }
}

// An image larger than 8 MiB (rasterize()'s colour sink streams its stores
// past the cache there) is the same as the scanlines, 8 and 16 bit.
TEST(RenderPng, LargeImageMatchesTheScanlines) {
  const Mesh m = test::creased_grid(5, 4, 7, true);
  RefineOptions ro;
  ro.levels = 3;
  const RefinedMesh r = refine(m, ro);
  RasterOptions o;
  o.view = default_view(m);
  o.width = 1601, o.height = 1403;  // 35.9 MB of floats; odd sizes: partial tiles
  const Image img = rasterize(r, o);
  ASSERT_GT(img.pixels.size() * sizeof(float), std::size_t{8} << 20);
  for (int depth : {8, 16}) EXPECT_EQ(encode_png(rasterize_scanlines(r, o, depth)), encode_png(img, depth)) << depth;
}

TEST(RenderPng, ScanlinesEncodeLikeTheImage) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.2f, 1.2f);  // clamping on both sides
  Image img(300, 257);  // several row blocks of the parallel filter
  for (float& v : img.pixels) v = u(rng);
  for (int depth : {8, 16}) {
    PngScanlines rows(img.width, img.height, depth);
    for (int r = 0; r < img.height; ++r)
      for (int i = 0; i < img.width * 4; ++i) {
        const float v = img.pixels[static_cast<size_t>(r) * img.width * 4 + i];
        if (depth == 8) {
          rows.row(r)[i] = png_sample8(v);
        } else {
          rows.row(r)[2 * i] = static_cast<unsigned char>(png_sample16(v) >> 8);
          rows.row(r)[2 * i + 1] = static_cast<unsigned char>(png_sample16(v) & 0xff);
        }
        EXPECT_EQ(depth == 8 ? png_sample8(v) : png_sample16(v), depth == 8 ? to_u8(v) : to_u16(v));
      }
    for (int level : {0, 1, 6}) {
      PngScanlines copy(img.width, img.height, depth);
      std::copy(rows.bytes.get(), rows.bytes.get() + (rows.row_bytes() + 1) * img.height, copy.bytes.get());
      EXPECT_EQ(encode_png(std::move(copy), level), encode_png(img, depth, level)) << depth << " " << level;
    }
  }
}

TEST(RenderPng, BadArgumentsAreRefused) {
  const Mesh m = test::irregular_disc();
  RenderOptions o;
  o.width = 16;
  EXPECT_THROW(render_png(m, o, 12), ArgumentError);
  EXPECT_THROW(render_png(m, o, 8, kMaxPngCompression + 1), ArgumentError);
  EXPECT_THROW(render_png(m, o, 8, -1), ArgumentError);
  EXPECT_THROW(PngScanlines(0, 5, 8), ArgumentError);
  EXPECT_THROW(PngScanlines(5, 5, 4), ArgumentError);
  EXPECT_THROW(encode_png(PngScanlines{}), ArgumentError);
}

}  // namespace
}  // namespace surf2d
