// Every vector export rendered by the programs users have (installed by
// scripts/install-deps.sh): PDF with poppler (pdftoppm) and MuPDF (mutool
// draw), PostScript and EPS with Ghostscript, SVG (mesh gradients) with
// Inkscape (at the native size only: it takes seconds per file). Each picture must match
// `surf2d render` of the same mesh at the same size and view:
//  * PSNR >= 35 dB over the mesh, the one-pixel band along the outline
//    excluded (how a viewer anti-aliases edges is its own choice: poppler
//    and Ghostscript do not anti-alias shadings);
//  * PSNR >= 35 dB over the whole image when the client renders at 4 x and
//    the picture is box-filtered down (the outline is where it should be);
//  * no seam: a pixel on a patch edge "stands out" when it deviates from its
//    8 neighbours' mean by more than 3/255 beyond what our own render shows
//    there (creases deviate legitimately) and beyond what the same client
//    shows there for the same patches written by Cairo's mesh pattern
//    (cairo_export.h): poppler fills patches with flat colours and bands,
//    Ghostscript samples colour per trapezoid and shifts steep gradients by
//    a fraction of a pixel along some patch edges, for any writer. A seam is
//    an edge along which most pixels stand out. No edge may be a seam, and
//    at most 0.5 % of all edge pixels may stand out.
// Meshes: n-gons, extraordinary vertices, holes, creases, edits.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <tuple>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "edits/evaluator.h"
#include "edits/mesh_file.h"
#include "gradmesh/png.h"
#include "gradmesh/render.h"
#include "gradmesh/view.h"
#include "halfedge/io.h"
#include "core/atomic_file.h"
#include "interchange/cairo_export.h"
#include "interchange/svg_export.h"
#include "interchange/svg_import.h"
#include "interchange/vector_export.h"
#include "interchange/vector_surface.h"
#include "client_images.h"

using namespace surf2d;
namespace fs = std::filesystem;
using namespace surf2d::clients;

namespace {

double deviation(const Rgb& im, int x, int y) {
  double worst = 0;
  for (int c = 0; c < 3; ++c) {
    double mean = 0;
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i)
        if (i || j) mean += im.at(x + i, y + j)[c];
    worst = std::max(worst, std::fabs(im.at(x, y)[c] - mean / 8));
  }
  return worst;
}

/// Pixels along every patch edge (16 samples per edge, one entry per pixel),
/// away from the outline: the places a seam would show.
std::vector<std::vector<std::pair<int, int>>> edge_pixel_runs(const VectorSurface& surface, const View& view, int W,
                                                              int H, const Rgb& ref) {
  std::vector<std::vector<std::pair<int, int>>> edges;
  const TensorPatches& P = surface.patches;
  static constexpr int er[4][4] = {{0, 0, 0, 0}, {0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}};
  static constexpr int ec[4][4] = {{0, 1, 2, 3}, {3, 3, 3, 3}, {3, 2, 1, 0}, {0, 0, 0, 0}};
  for (long long p = 0; p < P.size(); ++p)
    for (int e = 0; e < 4; ++e) {
      std::vector<std::pair<int, int>> pixels;
      for (int k = 1; k < 16; ++k) {
        const double t = k / 16.0, s = 1 - t;
        const double b[4] = {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
        Vec2 q{};
        for (int m = 0; m < 4; ++m) q = q + b[m] * P.point(p, er[e][m], ec[e][m]);
        const Vec2 px = to_pixel(view, W, H, q);
        const int x = static_cast<int>(px.x), y = static_cast<int>(px.y);
        if (x < 3 || y < 3 || x >= W - 3 || y >= H - 3) continue;
        bool near_outline = false;
        for (int j = -2; j <= 2 && !near_outline; ++j)
          for (int i = -2; i <= 2 && !near_outline; ++i)
            near_outline = ref.alpha[static_cast<size_t>(y + j) * W + x + i] < 1;
        if (!near_outline && (pixels.empty() || pixels.back() != std::pair{x, y})) pixels.emplace_back(x, y);
      }
      if (pixels.size() >= 3) edges.push_back(std::move(pixels));
    }
  return edges;
}

struct SeamCount {
  long long standing = 0, total = 0, seam_edges = 0;
  double worst = 0;
};

/// Pixels on patch edges that deviate from their 8 neighbours' mean by more
/// than 3/255 beyond both baselines; edges where most pixels do are seams.
/// `mark` (optional) gets the standing-out pixels in red.
SeamCount count_seams(const std::vector<std::vector<std::pair<int, int>>>& edges, const Rgb& img, const Rgb& ref,
                      const Rgb& baseline, Image* mark = nullptr) {
  SeamCount n;
  for (const auto& px : edges) {
    int out = 0;
    for (const auto& [x, y] : px) {
      const double excess = deviation(img, x, y) - std::max(deviation(ref, x, y), deviation(baseline, x, y));
      n.worst = std::max(n.worst, excess);
      const bool stands_out = excess > 3.0;
      out += stands_out;
      if (stands_out && mark) {
        float* q = mark->pixel(x, y);
        q[0] = q[3] = 1;
        q[1] = q[2] = 0;
      }
    }
    n.standing += out;
    n.total += static_cast<long long>(px.size());
    n.seam_edges += px.size() >= 4 && 2 * out > static_cast<int>(px.size());
  }
  return n;
}

struct Case {
  std::string name;
  Mesh mesh;
  Edits edits;
};

Case example_case(const std::string& name) {
  const MeshWithEdits f = read_mesh_with_edits(fs::path(SURF2D_SOURCE_DIR) / "examples" / (name + ".gmesh.json"));
  return {name, f.mesh, f.edits};
}

Case edited_grid() {
  Case c = example_case("grid");
  c.name = "grid+edits";
  VertexEdit pin;
  pin.color_mode = ColorEditMode::Pin;
  pin.pin = {0.05f, 0.1f, 0.6f};
  c.edits.set(2, 40, pin);
  VertexEdit move;
  move.move = {9, -6};
  c.edits.set(2, 100, move);
  return c;
}

class Clients : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Clients, MatchOurRenderWithoutSeams) {
  const Case c = GetParam() == "grid+edits" ? edited_grid() : example_case(GetParam());
  const fs::path dir = scratch();
  const int W = 320;
  RenderOptions ro;
  ro.width = W;
  RefineOptions refine;
  Image ref_image;
  View view = default_view(c.mesh);
  int H = 0;
  {
    const RenderPlan plan = plan_render(c.mesh, c.edits, ro);
    H = plan.height;
    ref_image = render(c.mesh, c.edits, ro);  // the one evaluation path, edits included
  }
  const Rgb ref = over_white(ref_image);
  const std::vector<char> inner = inner_mask(ref);
  const std::vector<char> all(inner.size(), 1);

  const VectorSurface surface = build_vector_surface(c.mesh, c.edits, refine, VectorExportOptions{});
  ASSERT_TRUE(surface.report.met) << surface.report.summary();
  const VectorPage page = make_page(view, W, H);
  write_pdf(surface, page, dir / "out.pdf");
  write_ps(surface, page, dir / "out.ps", false);
  write_ps(surface, page, dir / "out.eps", true);
  write_svg(surface, page, dir / "out.svg");
  write_bytes_atomic(dir / "cairo.pdf", format_with_cairo(surface, page, CairoFormat::Pdf));
  write_bytes_atomic(dir / "cairo.ps", format_with_cairo(surface, page, CairoFormat::Ps));

  // Pixels on patch edges (all of them, sampled finely), and the interior
  // pixels at least two pixels away from any edge: a seam is a pixel on an
  // edge that stands out from its neighbours more than any pixel off the
  // edges does (viewers that fill patches with flat colours, like poppler,
  // band everywhere; a seam is along the edges only).
  const auto edges = edge_pixel_runs(surface, view, W, H, ref);
  ASSERT_GT(edges.size(), 50u);
  struct Render {
    std::string client;
    fs::path native, big, cairo;
  };
  const double dpi = W / page.width_pt * 72.0;
  const std::string ws = std::to_string(W), hs = std::to_string(H), w4 = std::to_string(4 * W),
                    h4 = std::to_string(4 * H);
  auto R = [&](const std::string& name) { return dir / name; };
  run("pdftoppm", "-png -singlefile -scale-to-x " + ws + " -scale-to-y " + hs + " " + quote(R("out.pdf")) + " " +
                      quote(R("poppler")));
  run("pdftoppm", "-png -singlefile -scale-to-x " + w4 + " -scale-to-y " + h4 + " " + quote(R("out.pdf")) + " " +
                      quote(R("poppler4")));
  run("mutool", "draw -q -o " + quote(R("mupdf.png")) + " -w " + ws + " -h " + hs + " " + quote(R("out.pdf")));
  run("pdftoppm", "-png -singlefile -scale-to-x " + ws + " -scale-to-y " + hs + " " + quote(R("cairo.pdf")) + " " +
                      quote(R("cairo_poppler")));
  run("mutool", "draw -q -o " + quote(R("cairo_mupdf.png")) + " -w " + ws + " -h " + hs + " " + quote(R("cairo.pdf")));
  run("mutool", "draw -q -o " + quote(R("mupdf4.png")) + " -w " + w4 + " -h " + h4 + " " + quote(R("out.pdf")));
  for (const std::string ext : {"ps", "eps"}) {
    const std::string base = "-q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=png16m -r" + std::to_string(dpi) + " -g" + ws +
                             "x" + hs + (ext == "eps" ? " -dEPSCrop" : "");
    run("gs", base + " -sOutputFile=" + quote(R("gs_" + ext + ".png")) + " " + quote(R("out." + ext)));
    if (ext == "ps") run("gs", base + " -sOutputFile=" + quote(R("cairo_gs_ps.png")) + " " + quote(R("cairo.ps")));
    run("gs", base + " -dDownScaleFactor=4 -r" + std::to_string(4 * dpi) + " -g" + w4 + "x" + h4 +
                  " -sOutputFile=" + quote(R("gs4_" + ext + ".png")) + " " + quote(R("out." + ext)));
  }
  // Inkscape 1.2 renders SVG 2 mesh gradients through Cairo's mesh pattern.
  run("inkscape", "--export-type=png --export-filename=" + quote(R("inkscape.png")) + " -w " + ws + " -h " + hs +
                      " " + quote(R("out.svg")));
  {
    const Image native = read_png(R("inkscape.png"));
    ASSERT_EQ(native.width, W) << "Inkscape";
    ASSERT_EQ(native.height, H) << "Inkscape";
    const Rgb img = over_white(native);
    const double inner_psnr = psnr(ref, img, inner);
    EXPECT_GE(inner_psnr, 35.0) << c.name << " Inkscape (outline band excluded)";
    const double full_psnr = psnr(ref, img, all);
    EXPECT_GE(full_psnr, 30.0) << c.name << " Inkscape (whole image, native size)";
    // The baseline: the same patches as one mesh pattern on Cairo's image
    // surface, the rasteriser Inkscape uses, in the order and orientation
    // the SVG gives them (grids, turned patches: Cairo's rasteriser bands
    // along a patch's own directions, so the baseline must turn alike).
    VectorSurface as_written = surface;
    as_written.patches = svg_ordered_patches(surface, svg_mesh_grids(surface));
    ASSERT_EQ(as_written.patches.size(), surface.patches.size());
    write_bytes_atomic(R("cairo_image.png"), format_with_cairo(as_written, page, CairoFormat::Png));
    const Rgb cairo_image = over_white(read_png(R("cairo_image.png")));
    ASSERT_EQ(cairo_image.w, W);
    const SeamCount n = count_seams(edges, img, ref, cairo_image);
    EXPECT_EQ(n.seam_edges, 0) << c.name << " Inkscape: " << n.seam_edges << " of " << edges.size()
                               << " patch edges are seams";
    EXPECT_LE(n.standing, n.total / 200) << c.name << " Inkscape: " << n.standing << " of " << n.total
                                         << " pixels on patch edges stand out (worst " << n.worst << "/255)";
    RecordProperty(c.name + " Inkscape", std::to_string(inner_psnr) + " / " + std::to_string(full_psnr) +
                                             " dB, worst edge pixel " + std::to_string(n.worst) + "/255");
    std::cerr << c.name << " Inkscape: " << inner_psnr << " dB inner, " << full_psnr << " dB whole, " << n.standing
              << " of " << n.total << " edge pixels stand out\n";
  }
  const Render renders[] = {
      {"poppler (pdftoppm)", R("poppler.png"), R("poppler4.png"), R("cairo_poppler.png")},
      {"MuPDF (mutool draw)", R("mupdf.png"), R("mupdf4.png"), R("cairo_mupdf.png")},
      {"Ghostscript (PS)", R("gs_ps.png"), R("gs4_ps.png"), R("cairo_gs_ps.png")},
      // Cairo's EPS has a BoundingBox of the drawing, not of the page: its PS is the baseline.
      {"Ghostscript (EPS)", R("gs_eps.png"), R("gs4_eps.png"), R("cairo_gs_ps.png")}};
  for (const Render& r : renders) {
    const Image native = read_png(r.native);
    ASSERT_EQ(native.width, W) << r.client;
    ASSERT_EQ(native.height, H) << r.client;
    const Rgb img = over_white(native);
    const double inner_psnr = psnr(ref, img, inner);
    EXPECT_GE(inner_psnr, 35.0) << c.name << " " << r.client << " (outline band excluded)";
    const Image big = read_png(r.big);
    const Rgb fine = big.width == W ? over_white(big) : box_down(big, 4);  // Ghostscript downscales itself
    ASSERT_EQ(fine.w, W) << r.client;
    const double full_psnr = psnr(ref, fine, all);
    EXPECT_GE(full_psnr, 35.0) << c.name << " " << r.client << " (4x, whole image)";
    const Rgb cairo = over_white(read_png(r.cairo));
    ASSERT_EQ(cairo.w, W) << r.client << " (Cairo's file)";
    Image map = native;  // debugging aid (SURF2D_TEST_KEEP=DIR): the client's picture, seam pixels in red
    const SeamCount n = count_seams(edges, img, ref, cairo, &map);
    const long long standing = n.standing, total = n.total, seam_edges = n.seam_edges;
    const double worst = n.worst;
    if (const char* keep = std::getenv("SURF2D_TEST_KEEP")) {
      std::string n = c.name + "_" + r.client;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      write_png(map, fs::path(keep) / (n + ".png"));
      write_png(ref_image, fs::path(keep) / (c.name + "_ref.png"));
    }
    EXPECT_EQ(seam_edges, 0) << c.name << " " << r.client << ": " << seam_edges << " of " << edges.size()
                             << " patch edges are seams (most of their pixels stand out by more than 3/255 beyond"
                             << " our render and the client's render of Cairo's file)";
    EXPECT_LE(standing, total / 200) << c.name << " " << r.client << ": " << standing << " of " << total
                                     << " pixels on patch edges stand out (worst " << worst << "/255)";
    RecordProperty(c.name + " " + r.client, std::to_string(inner_psnr) + " / " + std::to_string(full_psnr) +
                                                " dB, worst edge pixel " + std::to_string(worst) + "/255, " +
                                                std::to_string(standing) + " of " + std::to_string(total) +
                                                " edge pixels stand out");
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Meshes, Clients,
                         ::testing::Values("grid", "decagon", "fan12", "annulus", "creases", "flower", "grid+edits"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(Clients, SeamCheckFindsCracks) {
  // The check above must see seams when there are some: every patch of the
  // grid pulled 1.5 px towards its centre leaves gaps along every edge
  // (poppler fills patches generously: gaps under ~1.5 px close up there).
  const Case c = example_case("grid");
  const fs::path dir = scratch();
  const int W = 320;
  RenderOptions ro;
  ro.width = W;
  const RenderPlan plan = plan_render(c.mesh, ro);
  const int H = plan.height;
  const Rgb ref = over_white(render(c.mesh, ro));
  const VectorSurface surface = build_vector_surface(c.mesh, c.edits, RefineOptions{}, VectorExportOptions{});
  const View view = default_view(c.mesh);
  const VectorPage page = make_page(view, W, H);
  VectorSurface cracked = surface;
  const double px = (view.x1 - view.x0) / W;
  for (long long p = 0; p < cracked.patches.size(); ++p) {
    Vec2 centre{};
    for (int k = 0; k < 16; ++k) centre = centre + (1.0 / 16) * cracked.patches.point(p, k / 4, k % 4);
    for (int k = 0; k < 16; ++k) {
      double* q = cracked.patches.xy.data() + 32 * p + 2 * k;
      const Vec2 d = Vec2{q[0], q[1]} - centre;
      const double len = norm(d);
      if (len > 0) {
        q[0] -= 1.5 * px * d.x / len;
        q[1] -= 1.5 * px * d.y / len;
      }
    }
  }
  write_pdf(cracked, page, dir / "cracked.pdf");
  write_bytes_atomic(dir / "cairo.pdf", format_with_cairo(surface, page, CairoFormat::Pdf));
  const std::string ws = std::to_string(W), hs = std::to_string(H);
  for (const std::string f : {"cracked", "cairo"}) {
    run("pdftoppm", "-png -singlefile -scale-to-x " + ws + " -scale-to-y " + hs + " " + quote(dir / (f + ".pdf")) +
                        " " + quote(dir / ("poppler_" + f)));
    run("mutool", "draw -q -o " + quote(dir / ("mupdf_" + f + ".png")) + " -w " + ws + " -h " + hs + " " +
                      quote(dir / (f + ".pdf")));
  }
  const auto edges = edge_pixel_runs(surface, view, W, H, ref);
  for (const std::string client : {"poppler", "mupdf"}) {
    const Rgb img = over_white(read_png(dir / (client + "_cracked.png")));
    const Rgb base = over_white(read_png(dir / (client + "_cairo.png")));
    const SeamCount n = count_seams(edges, img, ref, base);
    EXPECT_GT(n.seam_edges, static_cast<long long>(edges.size()) / 100) << client << ": " << n.seam_edges << " of " << edges.size() << " edges, " << n.standing << " of " << n.total << " pixels";
    EXPECT_GT(n.standing, n.total / 200) << client;
  }
  if (!std::getenv("SURF2D_TEST_KEEP")) fs::remove_all(dir);
}

// An Inkscape mesh gradient, imported, renders as Inkscape renders the
// original: bicubic (Inkscape's slope rule, interchange/bicubic_slopes.h) and
// coons (bilinear colour per patch), over the pixels inside the outline.
TEST(Clients, ImportedMeshGradientsLookAsInkscapeDrawsThem) {
  const fs::path dir = scratch();
  std::ifstream in(fs::path(SURF2D_SOURCE_DIR) / "tests/interchange/data/inkscape_2x2.svg");
  const std::string bicubic((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string coons = bicubic;
  coons.replace(coons.find(" type=\"bicubic\""), 15, "");
  for (const auto& [name, text, bound] :
       {std::tuple{std::string("bicubic"), bicubic, 30.0}, std::tuple{std::string("coons"), coons, 35.0}}) {
    const fs::path svg = dir / (name + ".svg"), png = dir / (name + ".png");
    std::ofstream(svg) << text;
    const SvgMeshImport imp = read_svg_meshes(svg);
    ASSERT_EQ(imp.meshes.size(), 1u);
    const int W = 120, H = 120;
    RenderOptions ro;
    ro.view = View{imp.page.x0, imp.page.y0, imp.page.x1, imp.page.y1};
    ro.width = W;
    ro.height = H;
    ro.space = imp.meshes[0].mesh.space;
    const Image ours = render(imp.meshes[0].mesh, imp.meshes[0].edits, ro);
    run("inkscape", "--export-type=png --export-filename=" + quote(png) + " " + quote(svg));
    const Image theirs = read_png(png);
    ASSERT_EQ(theirs.width, W);
    ASSERT_EQ(theirs.height, H);
    const Rgb a = over_white(ours), b = over_white(theirs);
    const double inner = psnr(a, b, inner_mask(a));
    EXPECT_GE(inner, bound) << name << ": our render of the import against Inkscape's render of the original";
    RecordProperty("inkscape_2x2.svg " + name + " import vs Inkscape", std::to_string(inner) + " dB");
    std::cerr << "inkscape_2x2.svg (" << name << ") import vs Inkscape: " << inner << " dB\n";
  }
  fs::remove_all(dir);
}

// The round trip an Inkscape user makes: a mesh gradient written the way
// Inkscape writes it -> import -> SVG export -> Inkscape renders it like
// `surf2d render` renders the import.
TEST(Clients, InkscapeMeshGradientRoundTrip) {
  const fs::path dir = scratch();
  const SvgMeshImport imp = read_svg_meshes(fs::path(SURF2D_SOURCE_DIR) / "tests/interchange/data/features.svg");
  ASSERT_EQ(imp.meshes.size(), 1u);
  const ImportedMesh& im = imp.meshes[0];
  const View page_view{imp.page.x0, imp.page.y0, imp.page.x1, imp.page.y1};
  const int W = 400, H = 200;
  RenderOptions ro;
  ro.view = page_view;
  ro.width = W;
  ro.height = H;
  ro.space = im.mesh.space;
  const Image ours = render(im.mesh, im.edits, ro);
  const VectorSurface surface = build_vector_surface(im.mesh, im.edits, RefineOptions{}, VectorExportOptions{});
  ASSERT_TRUE(surface.report.met) << surface.report.summary();
  write_svg(surface, make_page(page_view, W, H), dir / "back.svg");
  run("inkscape", "--export-type=png --export-filename=" + quote(dir / "back.png") + " -w " + std::to_string(W) +
                      " -h " + std::to_string(H) + " " + quote(dir / "back.svg"));
  const Image theirs = read_png(dir / "back.png");
  ASSERT_EQ(theirs.width, W);
  ASSERT_EQ(theirs.height, H);
  const Rgb a = over_white(ours), b = over_white(theirs);
  const double inner = psnr(a, b, inner_mask(a));
  EXPECT_GE(inner, 35.0) << "Inkscape's render of our export of the import";
  RecordProperty("features.svg round trip, Inkscape", std::to_string(inner) + " dB");
  std::cerr << "features.svg -> import -> SVG -> Inkscape: " << inner << " dB\n";
  fs::remove_all(dir);
}
