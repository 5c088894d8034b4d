// Per-face patch levels in the viewers users have (client_images.h): the
// export of a mesh with one extraordinary vertex with adaptive levels and
// with one level, rendered by poppler (pdftoppm), MuPDF (mutool draw) and
// Ghostscript (PS) at 1 x and 4 x. Adaptive must not crack: no pixel inside
// the mesh (away from the outline) shows the white page where our render is
// not near white; and it must look as good: PSNR >= 35 dB against `surf2d
// render`, at most 1 dB below the one-level export's in the same client.
#include <gtest/gtest.h>

#include "client_images.h"
#include "gradmesh/png.h"
#include "gradmesh/render.h"
#include "gradmesh/view.h"
#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"
#include "one_ev_mesh.h"

using namespace surf2d;
using namespace surf2d::clients;

namespace {

/// Pixels inside the mesh (alpha 1 in our render, not within the outline
/// band) that are page white in the client's picture while ours is not.
long long page_showing(const Rgb& ref, const Rgb& img, const std::vector<char>& inner) {
  long long n = 0;
  for (int y = 0; y < ref.h; ++y)
    for (int x = 0; x < ref.w; ++x) {
      const size_t i = static_cast<size_t>(y) * ref.w + x;
      if (!inner[i] || ref.alpha[i] < 1) continue;
      bool white = true, ref_white = true;
      for (int c = 0; c < 3; ++c) {
        white = white && img.at(x, y)[c] >= 254.5;
        ref_white = ref_white && ref.at(x, y)[c] >= 240;
      }
      n += white && !ref_white;
    }
  return n;
}

}  // namespace

TEST(ClientsAdaptive, NoCrackAndTheSamePictureAsOneLevel) {
  const Mesh m = test::one_extraordinary_vertex();
  const RefineOptions refine = test::catmull_clark();
  const int W = 320;
  RenderOptions ro;
  ro.width = W;
  ro.refine.scheme = Scheme::CatmullClark;
  const int H = plan_render(m, Edits{}, ro).height;
  const Rgb ref = over_white(render(m, Edits{}, ro));
  const std::vector<char> inner = inner_mask(ref);
  const fs::path dir = scratch();
  const VectorPage page = make_page(default_view(m), W, H);
  double psnr_of[2][3] = {};
  for (int adaptive = 0; adaptive < 2; ++adaptive) {
    VectorExportOptions o;
    o.level = 2;
    o.adaptive_levels = adaptive == 1;
    const VectorSurface s = build_vector_surface(m, Edits{}, refine, o);
    ASSERT_TRUE(s.report.met) << s.report.summary();
    if (adaptive) ASSERT_GT(s.report.coarse_faces, 50) << s.report.summary();
    const std::string tag = adaptive ? "adaptive" : "one";
    write_pdf(s, page, dir / (tag + ".pdf"));
    write_ps(s, page, dir / (tag + ".ps"), false);
    const std::string pdf = quote(dir / (tag + ".pdf"));
    for (int scale : {1, 4}) {
      const std::string w = std::to_string(scale * W), h = std::to_string(scale * H), n = tag + std::to_string(scale);
      run("pdftoppm", "-png -singlefile -scale-to-x " + w + " -scale-to-y " + h + " " + pdf + " " +
                          quote(dir / ("poppler" + n)));
      run("mutool", "draw -q -o " + quote(dir / ("mupdf" + n + ".png")) + " -w " + w + " -h " + h + " " + pdf);
      const double dpi = scale * W / page.width_pt * 72.0;
      run("gs", "-q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=png16m -r" + std::to_string(dpi) + " -g" + w + "x" + h +
                    " -sOutputFile=" + quote(dir / ("gs" + n + ".png")) + " " + quote(dir / (tag + ".ps")));
      const char* clients[3] = {"poppler", "mupdf", "gs"};
      for (int c = 0; c < 3; ++c) {
        const Image native = read_png(dir / (std::string(clients[c]) + n + ".png"));
        ASSERT_EQ(native.width, scale * W) << clients[c];
        const Rgb img = scale == 1 ? over_white(native) : box_down(native, scale);
        ASSERT_EQ(img.w, W);
        // At 4 x a crack pixel is a sixteenth of a pixel after the box filter:
        // count the big picture's own white pixels inside instead.
        if (scale == 4) {
          Rgb big_ref;  // our render at 4 x for the mask
          RenderOptions r4 = ro;
          r4.width = 4 * W;
          r4.height = 4 * H;
          big_ref = over_white(render(m, Edits{}, r4));
          const Rgb big = over_white(native);
          ASSERT_EQ(big_ref.h, big.h);
          EXPECT_EQ(page_showing(big_ref, big, inner_mask(big_ref)), 0) << tag << " " << clients[c] << " at 4 x";
          continue;
        }
        EXPECT_EQ(page_showing(ref, img, inner), 0) << tag << " " << clients[c];
        psnr_of[adaptive][c] = psnr(ref, img, inner);
        EXPECT_GE(psnr_of[adaptive][c], 35.0) << tag << " " << clients[c];
      }
    }
    std::cerr << tag << ": " << s.report.summary() << "; poppler " << psnr_of[adaptive][0] << " dB, MuPDF "
              << psnr_of[adaptive][1] << " dB, Ghostscript " << psnr_of[adaptive][2] << " dB\n";
  }
  for (int c = 0; c < 3; ++c) EXPECT_GE(psnr_of[1][c], psnr_of[0][c] - 1.0) << "client " << c;
  fs::remove_all(dir);
}
