// The rasteriser's public entry points (rasterize.h) and its tile sinks:
// float channels + coverage (rasterize_channels), sRGB + alpha
// (rasterize), PNG scanlines (rasterize_scanlines). The phases are in
// detail/raster_geometry.h (set-up, coverage, binning) and
// detail/raster_tiles.h (per-tile shading).
#include "gradmesh/rasterize.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/errors.h"
#include "core/parallel.h"
#include "core/srgb_encoder.h"
#include "core/static_count.h"
#include "gradmesh/detail/raster_geometry.h"
#include "gradmesh/detail/raster_tiles.h"

namespace surf2d {
namespace {

using detail::TileValues;
using detail::rasterize_tiles;

// Colour sink: sRGB colour and coverage alpha, or (0,0,0,0) where the pixel
// is not covered or no colour was found.
// Stream: non-temporal stores (write_color_tile() below).
template <ColorSpace S, bool Stream>
void write_color_tile_as(const SrgbEncoder& enc, const TileValues& tv, int W, Image& img) {
  float srgb[3 * 1024 + 1];  // one tile row (tile_size <= 1024), + 1 for the 4-wide loads
#if defined(__SSE2__)
  auto store = [](float* p, __m128 v) {
    if constexpr (Stream)
      _mm_stream_ps(p, v);
    else
      _mm_storeu_ps(p, v);
  };
#endif
  // Every pixel of the tile is written (the image is not initialised,
  // Image::uninitialized(); each pixel is one tile's): zeros outside the
  // first to the last pixel that got values, one store per pixel.
  auto zeros = [&](float* p, int count) {
#if defined(__SSE2__)
    for (int k = 0; k < count; ++k) store(p + 4 * k, _mm_setzero_ps());
#else
    std::fill(p, p + 4 * static_cast<size_t>(count), 0.0f);
#endif
  };
  for (int r = 0; r < tv.h; ++r) {
    const std::uint8_t* own = tv.owner.data() + static_cast<size_t>(r) * tv.w;
    int first = 0, last = tv.w - 1;
    while (first <= last && own[first] == 0) ++first;
    while (last >= first && own[last] == 0) --last;
    float* row = img.pixel(tv.x0, tv.y0 + r);
    if (first > last) {
      zeros(row, tv.w);
      continue;
    }
    zeros(row, first);
    zeros(row + 4 * static_cast<size_t>(last + 1), tv.w - 1 - last);
    const int n = last - first + 1;
    float* out = row + 4 * static_cast<size_t>(first);
    const float* al = tv.alpha + static_cast<size_t>(r) * W + tv.x0 + first;
    own += first;
    // The sRGB colours: for the sRGB working space the clamp to [0, 1] below
    // (SrgbEncoder::encode_n()'s maxps / minps, read straight from the
    // tile's values: the same bits); else encode_n() into `srgb`.
    const float* val = tv.val.data() + 3 * (static_cast<size_t>(r) * tv.w + first);
    constexpr bool kClampOnly = S == ColorSpace::SRGB;
    const float* rgb = val;
    if constexpr (!kClampOnly) {
      enc.encode_n<S>(val, srgb, n);
      srgb[3 * n] = 0.0f;
      rgb = srgb;
    }
    int cx = 0;
#if defined(__SSE2__)
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    auto colour = [&](const float* c) {
      const __m128 v = _mm_loadu_ps(c);
      if constexpr (kClampOnly) return _mm_min_ps(_mm_max_ps(v, zero), one);
      return v;
    };
    for (; cx + 4 <= n; cx += 4, out += 16) {  // 4 pixels: 12 colour floats -> 4 (r, g, b, alpha) or 0
      const float* c = rgb + 3 * cx;
      const __m128 v0 = colour(c), v1 = colour(c + 4), v2 = colour(c + 8);
      const __m128 a = _mm_loadu_ps(al + cx);
      std::int32_t own4;
      std::memcpy(&own4, own + cx, 4);
      __m128i o = _mm_cvtsi32_si128(own4);
      o = _mm_unpacklo_epi16(_mm_unpacklo_epi8(o, _mm_setzero_si128()), _mm_setzero_si128());
      const __m128 m = _mm_andnot_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(o, _mm_setzero_si128())), _mm_cmpgt_ps(a, zero));
      const __m128 p0 = _mm_shuffle_ps(v0, _mm_shuffle_ps(v0, a, _MM_SHUFFLE(0, 0, 2, 2)), _MM_SHUFFLE(2, 0, 1, 0));
      const __m128 p1 = _mm_shuffle_ps(_mm_shuffle_ps(v0, v1, _MM_SHUFFLE(0, 0, 3, 3)),
                                       _mm_shuffle_ps(v1, a, _MM_SHUFFLE(1, 1, 1, 1)), _MM_SHUFFLE(2, 0, 2, 0));
      const __m128 p2 = _mm_shuffle_ps(v1, _mm_shuffle_ps(v2, a, _MM_SHUFFLE(2, 2, 0, 0)), _MM_SHUFFLE(2, 0, 3, 2));
      const __m128 p3 = _mm_shuffle_ps(v2, _mm_shuffle_ps(v2, a, _MM_SHUFFLE(3, 3, 3, 3)), _MM_SHUFFLE(2, 0, 2, 1));
      if (_mm_movemask_ps(m) == 15) {  // (inside a run nearly always: all four drawn)
        store(out, p0), store(out + 4, p1), store(out + 8, p2), store(out + 12, p3);
        continue;
      }
      store(out, _mm_and_ps(p0, _mm_shuffle_ps(m, m, _MM_SHUFFLE(0, 0, 0, 0))));
      store(out + 4, _mm_and_ps(p1, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 1, 1, 1))));
      store(out + 8, _mm_and_ps(p2, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 2, 2, 2))));
      store(out + 12, _mm_and_ps(p3, _mm_shuffle_ps(m, m, _MM_SHUFFLE(3, 3, 3, 3))));
    }
    for (; cx < n; ++cx, out += 4) {  // (r, g, b, alpha) or 0, one store per pixel
      const __m128 rgbx = colour(rgb + 3 * cx);
      const __m128 bxaa = _mm_unpackhi_ps(rgbx, _mm_set1_ps(al[cx]));  // (b, a, x, a)
      const __m128 rgba = _mm_shuffle_ps(rgbx, bxaa, _MM_SHUFFLE(1, 0, 1, 0));
      const bool on = (al[cx] > 0) & (own[cx] != 0);
      store(out, _mm_and_ps(rgba, _mm_castsi128_ps(_mm_set1_epi32(-static_cast<int>(on)))));
    }
#endif
    if (cx < n && kClampOnly) {  // (no SSE2: encode_n() of the rest)
      enc.encode_n<S>(rgb + 3 * cx, srgb + 3 * cx, n - cx);
      rgb = srgb;
    }
    for (; cx < n; ++cx, out += 4) {  // (selects, no branches)
      const bool on = (al[cx] > 0) & (own[cx] != 0);
      out[0] = on ? rgb[3 * cx] : 0.0f;
      out[1] = on ? rgb[3 * cx + 1] : 0.0f;
      out[2] = on ? rgb[3 * cx + 2] : 0.0f;
      out[3] = on ? al[cx] : 0.0f;
    }
  }
#if defined(__SSE2__)
  if constexpr (Stream) _mm_sfence();  // (the non-temporal stores are visible before the tile is done)
#endif
}

template <ColorSpace S>
void write_color_tile(const SrgbEncoder& enc, const TileValues& tv, int W, Image& img) {
#if defined(__SSE2__)
  // Pixels are 16 bytes: with the image 16-byte aligned (operator new's
  // alignment) and larger than the caches (8 MiB), non-temporal stores skip
  // reading the image's lines into the cache before writing them.
  const bool stream = (reinterpret_cast<std::uintptr_t>(img.pixels.data()) & 15) == 0 &&
                      img.pixels.size() * sizeof(float) > (std::size_t{8} << 20);
  if (stream) return write_color_tile_as<S, true>(enc, tv, W, img);
#endif
  write_color_tile_as<S, false>(enc, tv, W, img);
}

// Scanline sink: every pixel of the tile's rows as to_u8 / to_u16 of what
// write_color_tile() stores (0 where not drawn: the buffer starts
// uninitialised).
template <ColorSpace S>
void write_scanline_tile(const SrgbEncoder& enc, const TileValues& tv, int W, PngScanlines& rows) {
  float srgb[3 * 1024 + 1];  // one tile row (tile_size <= 1024), + 1 for the 4-wide loads
  const int depth = rows.bit_depth / 8;
  for (int r = 0; r < tv.h; ++r) {
    const std::uint8_t* own = tv.owner.data() + static_cast<size_t>(r) * tv.w;
    unsigned char* row = rows.row(tv.y0 + r) + static_cast<size_t>(tv.x0) * 4 * depth;
    int first = 0, last = tv.w - 1;
    while (first <= last && own[first] == 0) ++first;
    while (last >= first && own[last] == 0) --last;
    if (first > last) {
      std::memset(row, 0, static_cast<size_t>(tv.w) * 4 * depth);
      continue;
    }
    std::memset(row, 0, static_cast<size_t>(first) * 4 * depth);
    std::memset(row + static_cast<size_t>(last + 1) * 4 * depth, 0, static_cast<size_t>(tv.w - 1 - last) * 4 * depth);
    const int n = last - first + 1;
    const float* al = tv.alpha + static_cast<size_t>(r) * W + tv.x0 + first;
    own += first;
    enc.encode_n<S>(tv.val.data() + 3 * (static_cast<size_t>(r) * tv.w + first), srgb, n);
    srgb[3 * n] = 0.0f;
    unsigned char* out = row + static_cast<size_t>(first) * 4 * depth;
    if (depth == 1) {
      int cx = 0;
#if defined(__SSE2__)
      // png_sample8() of (r, g, b, alpha) in 4 lanes, the same operations:
      // float v * 255, to double, + 0.5, truncated; 0 unless v > 0; 255 from v >= 1.
      const __m128 k255 = _mm_set1_ps(255.0f), one = _mm_set1_ps(1.0f), zero = _mm_setzero_ps();
      const __m128d half = _mm_set1_pd(0.5);
      for (; cx < n; ++cx, out += 4) {
        const __m128 rgbx = _mm_loadu_ps(srgb + 3 * cx);
        const __m128 v = _mm_shuffle_ps(rgbx, _mm_unpackhi_ps(rgbx, _mm_set1_ps(al[cx])), _MM_SHUFFLE(1, 0, 1, 0));
        const __m128 t = _mm_mul_ps(v, k255);
        const __m128i lo = _mm_cvttpd_epi32(_mm_add_pd(_mm_cvtps_pd(t), half));
        const __m128i hi = _mm_cvttpd_epi32(_mm_add_pd(_mm_cvtps_pd(_mm_movehl_ps(t, t)), half));
        __m128i q = _mm_unpacklo_epi64(lo, hi);
        const __m128i pos = _mm_castps_si128(_mm_cmpgt_ps(v, zero)), full = _mm_castps_si128(_mm_cmpge_ps(v, one));
        q = _mm_or_si128(_mm_andnot_si128(full, _mm_and_si128(q, pos)), _mm_and_si128(full, _mm_set1_epi32(255)));
        const bool on = (al[cx] > 0) & (own[cx] != 0);
        q = _mm_and_si128(q, _mm_set1_epi32(-static_cast<int>(on)));
        const std::int32_t bytes = _mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(q, q), q));
        std::memcpy(out, &bytes, 4);
      }
#endif
      for (; cx < n; ++cx, out += 4) {
        const bool on = (al[cx] > 0) & (own[cx] != 0);
        out[0] = on ? png_sample8(srgb[3 * cx]) : 0;
        out[1] = on ? png_sample8(srgb[3 * cx + 1]) : 0;
        out[2] = on ? png_sample8(srgb[3 * cx + 2]) : 0;
        out[3] = on ? png_sample8(al[cx]) : 0;
      }
    } else {
      for (int cx = 0; cx < n; ++cx, out += 8) {
        const bool on = (al[cx] > 0) & (own[cx] != 0);
        const float v[4] = {srgb[3 * cx], srgb[3 * cx + 1], srgb[3 * cx + 2], al[cx]};
        for (int k = 0; k < 4; ++k) {
          const std::uint16_t u = on ? png_sample16(v[k]) : 0;
          out[2 * k] = static_cast<unsigned char>(u >> 8);  // big-endian
          out[2 * k + 1] = static_cast<unsigned char>(u & 0xff);
        }
      }
    }
  }
}

template <int C>
void rasterize_channels_as(const RasterMesh& mesh, const RasterOptions& o, ChannelImage& img) {
  const int n = mesh.channels;
  img.values.assign(static_cast<size_t>(img.width) * img.height * n, 0.0f);
  img.coverage.assign(static_cast<size_t>(img.width) * img.height, 0.0f);
  // the tile's part inside the image (img.x0, img.y0, img.width, img.height of the whole one)
  const int wx0 = img.x0, wy0 = img.y0, wx1 = img.x0 + img.width, wy1 = img.y0 + img.height;
  rasterize_tiles<C>(mesh, o, [&](const TileValues& tv) {
    const int c0 = std::max(tv.x0, wx0), c1 = std::min(tv.x0 + tv.w, wx1);
    const int r0 = std::max(tv.y0, wy0), r1 = std::min(tv.y0 + tv.h, wy1);
    for (int y = r0; y < r1; ++y) {
      const int r = y - tv.y0;
      float* out = img.pixel(c0 - wx0, y - wy0);
      float* cov = img.coverage.data() + static_cast<size_t>(y - wy0) * img.width + (c0 - wx0);
      const float* al = tv.alpha + static_cast<size_t>(r) * o.width + c0;
      const std::uint8_t* own = tv.owner.data() + static_cast<size_t>(r) * tv.w + (c0 - tv.x0);
      const float* in = tv.val.data() + (static_cast<size_t>(r) * tv.w + (c0 - tv.x0)) * n;
      for (int cx = 0; cx < c1 - c0; ++cx, out += n, in += n) {
        if (!(al[cx] > 0) || own[cx] == 0) continue;  // no value found: not drawn (values stay 0)
        cov[cx] = al[cx];
        std::copy(in, in + StaticCount<C>::get(n), out);
      }
    }
  });
}

}  // namespace

RasterMesh raster_mesh(const RefinedMesh& m) {
  static_assert(sizeof(m.colors[0]) == 3 * sizeof(double), "colour triples must be packed");
  RasterMesh r;
  r.positions = m.positions;
  r.values = m.colors.empty() ? nullptr : m.colors.data()->data();
  r.channels = 3;
  r.stride = 3;
  r.face_offsets = m.face_offsets;
  r.face_vertices = m.face_vertices;
  return r;
}

ChannelImage rasterize_channels(const RasterMesh& mesh, const RasterOptions& options) {
  detail::check_raster_input(mesh, options);
  ChannelImage img;
  img.width = options.width, img.height = options.height, img.channels = mesh.channels;
  if (!options.window.empty()) {
    img.x0 = options.window.x0, img.y0 = options.window.y0;
    img.width = options.window.x1 - options.window.x0, img.height = options.window.y1 - options.window.y0;
  }
  with_threads(options.threads, [&] {
    switch (mesh.channels) {
      case 1: return rasterize_channels_as<1>(mesh, options, img);
      case 2: return rasterize_channels_as<2>(mesh, options, img);
      case 3: return rasterize_channels_as<3>(mesh, options, img);
      case 4: return rasterize_channels_as<4>(mesh, options, img);
      default: return rasterize_channels_as<0>(mesh, options, img);
    }
  });
  return img;
}

void rasterize_channel_tiles(const RasterMesh& mesh, const RasterOptions& options,
                             const std::function<void(const ChannelTile&)>& sink) {
  detail::check_raster_input(mesh, options);
  auto run = [&]<int C>() {
    rasterize_tiles<C>(mesh, options, [&](const TileValues& tv) {
      ChannelTile t;
      t.x0 = tv.x0, t.y0 = tv.y0, t.w = tv.w, t.h = tv.h, t.channels = mesh.channels;
      t.values = tv.val.data();
      t.drawn = tv.owner.data();
      t.coverage = tv.alpha + tv.x0;
      t.coverage_stride = options.width;
      sink(t);
    });
  };
  with_threads(options.threads, [&] {
    switch (mesh.channels) {
      case 1: return run.template operator()<1>();
      case 2: return run.template operator()<2>();
      case 3: return run.template operator()<3>();
      case 4: return run.template operator()<4>();
      default: return run.template operator()<0>();
    }
  });
}

namespace {

// The colour paths (rasterize() to an Image, rasterize_scanlines()): the
// checks, prepare() inside the thread scope, then every shaded tile to
// write.template operator()<S>(encoder, tile) for the working space S.
template <class Prepare, class Write>
void rasterize_color(const RasterMesh& mesh, ColorSpace space, const RasterOptions& options, const char* what,
                     const Prepare& prepare, const Write& write) {
  if (mesh.channels != 3)
    throw ArgumentError(std::string(what) + ": a colour image needs 3 channels per vertex, not " +
                        std::to_string(mesh.channels));
  detail::check_raster_input(mesh, options);
  if (!options.window.empty())
    throw ArgumentError(std::string(what) + ": a sub-window (RasterOptions::window) is for rasterize_channels() only");
  with_threads(options.threads, [&] {
    prepare();
    const SrgbEncoder enc(space);
    rasterize_tiles<3>(mesh, options, [&](const TileValues& tv) {
      switch (space) {
        case ColorSpace::SRGB: return write.template operator()<ColorSpace::SRGB>(enc, tv);
        case ColorSpace::Linear: return write.template operator()<ColorSpace::Linear>(enc, tv);
        case ColorSpace::Lab: return write.template operator()<ColorSpace::Lab>(enc, tv);
      }
    });
  });
}

}  // namespace

void rasterize_into(const RasterMesh& mesh, ColorSpace space, const RasterOptions& options, Image& img) {
  rasterize_color(
      mesh, space, options, "rasterize",
      [&] {
        // (the tiles write every pixel: no clearing, and an image of the right size is reused)
        if (img.width != options.width || img.height != options.height ||
            img.pixels.size() != static_cast<size_t>(options.width) * options.height * 4)
          img = Image::uninitialized(options.width, options.height, options.threads);
      },
      [&]<ColorSpace S>(const SrgbEncoder& enc, const TileValues& tv) { write_color_tile<S>(enc, tv, options.width, img); });
}

Image rasterize(const RasterMesh& mesh, ColorSpace space, const RasterOptions& options) {
  Image img;
  rasterize_into(mesh, space, options, img);
  return img;
}

PngScanlines rasterize_scanlines(const RasterMesh& mesh, ColorSpace space, const RasterOptions& options,
                                 int bit_depth) {
  PngScanlines rows;
  rasterize_color(
      mesh, space, options, "rasterize_scanlines",
      [&] { rows = PngScanlines(options.width, options.height, bit_depth); },
      [&]<ColorSpace S>(const SrgbEncoder& enc, const TileValues& tv) {
        write_scanline_tile<S>(enc, tv, options.width, rows);
      });
  return rows;
}

namespace {
void check_refined_colors(const RefinedMesh& mesh) {
  if (mesh.colors.size() != mesh.positions.size())
    throw ArgumentError("rasterize: the refined mesh has " + std::to_string(mesh.positions.size()) +
                        " positions but " + std::to_string(mesh.colors.size()) + " colours");
  if (mesh.has_fvar() &&
      (mesh.fvar_corners.size() != mesh.face_vertices.size() || mesh.fvar_vertex.size() != mesh.fvar_colors.size()))
    throw ArgumentError("rasterize: the refined mesh's face-varying colours do not match its corners");
}

}  // namespace

RasterMesh raster_mesh_with_seams(const RefinedMesh& mesh, std::vector<Vec2>& positions) {
  check_refined_colors(mesh);
  if (!mesh.has_fvar()) return raster_mesh(mesh);
  positions.resize(mesh.fvar_vertex.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    const int v = mesh.fvar_vertex[i];
    if (v < 0 || v >= mesh.num_vertices())
      throw ArgumentError("rasterize: face-varying value " + std::to_string(i) + " lies at no vertex");
    positions[i] = mesh.positions[static_cast<size_t>(v)];
  }
  RasterMesh r;
  r.positions = positions;
  r.values = mesh.fvar_colors.empty() ? nullptr : mesh.fvar_colors.data()->data();
  r.channels = 3;
  r.stride = 3;
  r.face_offsets = mesh.face_offsets;
  r.face_vertices = mesh.fvar_corners;
  r.weld = mesh.fvar_vertex;
  return r;
}

PngScanlines rasterize_scanlines(const RefinedMesh& mesh, const RasterOptions& options, int bit_depth) {
  std::vector<Vec2> positions;
  return rasterize_scanlines(raster_mesh_with_seams(mesh, positions), mesh.space, options, bit_depth);
}

Image rasterize(const RefinedMesh& mesh, const RasterOptions& options) {
  std::vector<Vec2> positions;
  return rasterize(raster_mesh_with_seams(mesh, positions), mesh.space, options);
}

}  // namespace surf2d
