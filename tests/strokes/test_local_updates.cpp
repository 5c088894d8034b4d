// The stroke pipeline's local per-pixel stages (strokes/incremental.h):
// after every step of random edit sequences (edge strokes added over the
// photo's edges, some crossing, barriers, texture strokes, strokes removed,
// lambda, sigma, w changed) the kept pipeline's result equals a from-scratch
// strokes::enhance() of the same strokes, bit for bit — D, owner, coverage,
// the output samples, the statistics, the warnings — and most updates were
// local (rendered on less than the whole photo), so the comparison exercised
// the windows and not only the fall-back to the whole photo.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "cornsweet/apply.h"
#include "cornsweet/surfaces.h"
#include "photo/photo.h"
#include "strokes/incremental.h"
#include "strokes/stroke_set.h"
#include "strokes/strokes.h"
#include "svg/document.h"
#include "tests/cornsweet/synthetic.h"

#include <tbb/task_arena.h>

using namespace surf2d;
using namespace surf2d::strokes;

namespace {

constexpr int kW = 240, kH = 180;

/// A bright disc, a dark bar, a darker square and a ramp: several separate edges.
photo::Photo scene() {
  photo::Photo p = test::synthetic(kW, kH, [](double x, double y) {
    if (std::hypot(x - 80, y - 80) < 42) return 0.75;
    if (x >= 170 && x < 220 && y >= 25 && y < 150) return 0.15;
    if (x >= 20 && x < 60 && y >= 140 && y < 172) return 0.05;
    return 0.35 + 0.2 * x / kW;
  });
  p.source = "scene.png";
  return p;
}

struct Painted {
  std::string svg;  // one SVG element
};

/// A random stroke: mostly edge strokes along one of the scene's edges (a
/// piece of the disc's rim, the bar's left or right side, the square's top,
/// or across them), else a barrier or a texture stroke.
Painted random_stroke(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  char buf[400];
  const double kind = u(rng);
  const double w = 8 + 8 * u(rng);
  if (kind < 0.6) {
    const int which = static_cast<int>(u(rng) * 5);
    if (which <= 1) {  // an arc of the rim (radius 42 around (80, 80))
      const double a0 = 2 * M_PI * u(rng), a1 = a0 + 0.8 + 2.5 * u(rng);
      std::string d;
      for (int k = 0; k <= 12; ++k) {
        const double a = a0 + (a1 - a0) * k / 12;
        std::snprintf(buf, sizeof buf, "%s%.2f %.2f ", k ? "L" : "M", 80 + 42 * std::cos(a), 80 + 42 * std::sin(a));
        d += buf;
      }
      std::snprintf(buf, sizeof buf, "<path d=\"%s\" stroke=\"#00ff00\" stroke-width=\"%.1f\" fill=\"none\"/>",
                    d.c_str(), w);
    } else if (which == 2) {  // a side of the bar
      const double x = u(rng) < 0.5 ? 170 : 220, ya = 30 + 40 * u(rng), yb = ya + 30 + 50 * u(rng);
      std::snprintf(buf, sizeof buf,
                    "<path d=\"M%.2f %.2f L%.2f %.2f\" stroke=\"#00ff00\" stroke-width=\"%.1f\" fill=\"none\"/>", x,
                    ya, x + 1.5 * (u(rng) - 0.5), yb, w);
    } else if (which == 3) {  // the square's top or the bar's top (a junction with its sides, sometimes)
      const bool sq = u(rng) < 0.5;
      std::snprintf(buf, sizeof buf,
                    "<path d=\"M%.2f %.2f L%.2f %.2f\" stroke=\"#00ff00\" stroke-width=\"%.1f\" fill=\"none\"/>",
                    sq ? 18.0 : 165.0, sq ? 140.0 : 25.0, sq ? 62.0 : 225.0, sq ? 140.5 : 25.5, w);
    } else {  // across the rim and into the ramp (crosses earlier strokes)
      const double y = 50 + 60 * u(rng);
      std::snprintf(buf, sizeof buf,
                    "<path d=\"M%.2f %.2f L%.2f %.2f\" stroke=\"#00ff00\" stroke-width=\"%.1f\" fill=\"none\"/>", 30.0,
                    y, 130.0, y + 10 * (u(rng) - 0.5), w);
    }
  } else if (kind < 0.8) {
    const double x = 110 + 50 * u(rng), y = 20 + 140 * u(rng);
    std::snprintf(buf, sizeof buf,
                  "<path d=\"M%.2f %.2f L%.2f %.2f\" stroke=\"#ff0000\" stroke-width=\"%.1f\" fill=\"none\"/>", x, y,
                  x + 10 * (u(rng) - 0.5), y + 20 + 30 * u(rng), 4 + 4 * u(rng));
  } else {
    const double x = 40 + 140 * u(rng), y = 30 + 120 * u(rng);
    std::snprintf(buf, sizeof buf, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.1f\" fill=\"%s\"/>", x, y, 6 + 10 * u(rng),
                  u(rng) < 0.5 ? "#0000ff" : "#ffffff");
  }
  return {buf};
}

StrokeSet set_of(const std::vector<Painted>& list) {
  std::string body;
  for (const Painted& p : list) body += p.svg;
  const std::string text = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(kW) + "\" height=\"" +
                           std::to_string(kH) + "\" viewBox=\"0 0 " + std::to_string(kW) + " " + std::to_string(kH) +
                           "\">" + body + "</svg>";
  return svg_strokes(svg::parse_svg(text, "strokes.svg"), kW, kH);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Where the kept result differs from the fresh one ("" when nowhere).
std::string difference(const Result& kept, const Result& fresh) {
  const cornsweet::Result &a = kept.r, &b = fresh.r;
  if (!same_bits(a.depth.D.v, b.depth.D.v)) {
    for (std::size_t i = 0; i < a.depth.D.v.size() && i < b.depth.D.v.size(); ++i)
      if (std::memcmp(&a.depth.D.v[i], &b.depth.D.v[i], sizeof(float)) != 0)
        return "D at (" + std::to_string(i % kW) + ", " + std::to_string(i / kW) + "): " +
               std::to_string(a.depth.D.v[i]) + " kept, " + std::to_string(b.depth.D.v[i]) + " fresh";
    return "D's size";
  }
  if (!same_bits(a.depth.owner, b.depth.owner)) return "owner";
  if (!same_bits(a.depth.coverage.v, b.depth.coverage.v)) return "coverage";
  if (!same_bits(a.output.samples, b.output.samples)) return "output samples";
  if (a.stats.wrong_side != b.stats.wrong_side || a.stats.filled != b.stats.filled ||
      a.stats.guarded != b.stats.guarded)
    return "stats: wrong side " + std::to_string(a.stats.wrong_side) + " / " + std::to_string(b.stats.wrong_side) +
           ", filled " + std::to_string(a.stats.filled) + " / " + std::to_string(b.stats.filled) + ", guarded " +
           std::to_string(a.stats.guarded) + " / " + std::to_string(b.stats.guarded);
  if (kept.barrier_zeroed != fresh.barrier_zeroed) return "barrier_zeroed";
  if (a.warnings != b.warnings) return "warnings";
  if (a.surfaces.size() != b.surfaces.size()) return "surface count";
  return "";
}

}  // namespace

TEST(LocalUpdates, RandomEditSequencesEqualFreshRunsBitForBit) {
  const photo::Photo photo = scene();
  int steps = 0, local = 0, partial = 0, rendered_nothing = 0, whole_early = 0, matched = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    Options o;
    o.cornsweet.surface.lambda = 1.5;
    if (seed % 3 == 0) o.cornsweet.surface.extent = 25;  // a finite sigma: small windows
    if (seed == 5) o.channel = Channel::Rgb;
    if (seed == 4) o.channel = Channel::Chroma;
    Pipeline pipeline(photo, o);
    std::vector<Painted> list;
    for (int step = 0; step < 12; ++step) {
      const double what = u(rng);
      if (what < 0.55 || list.empty()) {
        list.push_back(random_stroke(rng));
      } else if (what < 0.75) {
        list.erase(list.begin() + static_cast<long>(u(rng) * list.size()));
      } else if (what < 0.85) {
        o.cornsweet.surface.lambda = 0.5 + 2 * u(rng);
        pipeline.set_options(o);
      } else if (what < 0.93) {
        o.cornsweet.surface.weight = 0.4 + 1.2 * u(rng);
        pipeline.set_options(o);
      } else {
        o.cornsweet.surface.extent = u(rng) < 0.5 ? HUGE_VAL : 15 + 30 * u(rng);
        pipeline.set_options(o);
      }
      if (list.empty()) continue;
      const StrokeSet set = set_of(list);
      bool has_edge = false;
      for (const Stroke& s : set.strokes) has_edge |= s.role == Role::Edge;
      if (!has_edge) continue;  // enhance() needs an edge stroke; so does the viewer's update
      const Result& kept = pipeline.run(set);
      const PipelineUpdate& up = pipeline.last_update();
      const Result fresh = enhance(photo, set, o);
      ++steps;
      local += up.local;
      partial += up.local && up.render_pixels < kW * kH;
      rendered_nothing += up.local && up.render_pixels == 0;
      whole_early += up.local && up.faces_whole_early;
      matched += up.local && up.faces_matched > 0;
      const std::string diff = difference(kept, fresh);
      EXPECT_EQ(diff, "") << "seed " << seed << ", step " << step << " (" << list.size() << " strokes, "
                          << (up.local ? "local, " + std::to_string(up.render_pixels) + " px rendered" : "whole photo")
                          << ")";
    }
  }
  // the windows were exercised, not only the whole-photo fall-back
  EXPECT_GT(steps, 40);
  EXPECT_GT(local, steps / 3) << local << " of " << steps << " local";
  EXPECT_GT(partial, steps / 4) << partial << " of " << steps << " on a part of the photo";
  // both ways of the face comparison: stopped on a whole window, matched by content
  EXPECT_GT(whole_early, 0);
  EXPECT_GT(matched, 0);
  std::printf("local updates: %d of %d steps (%d on part of the photo, %d rendered nothing; faces matched by content in "
              "%d, stopped on a whole window in %d)\n",
              local, steps, partial, rendered_nothing, matched, whole_early);
}

TEST(LocalUpdates, ANewSeparateEdgeRendersOnlyNearIt) {
  // a finite sigma: the bar's edge stroke reaches 20 px; the disc's meshes
  // stay, so D is rendered on a window of the bar's rows from its tile on
  const photo::Photo photo = scene();
  Options o;
  o.cornsweet.surface.extent = 20;
  Pipeline pipeline(photo, o);
  std::vector<Painted> list;
  list.push_back({"<circle cx=\"80\" cy=\"80\" r=\"42\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"});
  pipeline.run(set_of(list));
  EXPECT_FALSE(pipeline.last_update().local);  // the first run: the whole photo
  list.push_back({"<path d=\"M220 40 L220 140\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"});
  const StrokeSet set = set_of(list);
  const Result& kept = pipeline.run(set);
  const PipelineUpdate& up = pipeline.last_update();
  ASSERT_TRUE(up.local);
  EXPECT_GT(up.render_pixels, 0);
  EXPECT_LT(up.render_pixels, kW * kH / 2) << "rendered " << up.render_pixels;
  EXPECT_LT(up.finish_pixels, kW * kH * 3 / 4) << "finished " << up.finish_pixels;
  EXPECT_EQ(difference(kept, enhance(photo, set, o)), "");
}

TEST(LocalUpdates, TheFaceMatchingStopsOnceDsWindowIsTheWholePhoto) {
  // sigma inf: the bar's new edge cuts the rim's outer surface, every face of
  // which changes, so D's window is the whole photo; the matching of the
  // faces by content stops as soon as the window is known to be whole (after
  // the faces whose key the other mesh lacks), and the result is still
  // enhance()'s. With sigma 20 the window stays part of the photo and every
  // pair is matched to the end.
  const photo::Photo photo = scene();
  for (const double sigma : {HUGE_VAL, 20.0}) {
    Options o;
    o.cornsweet.surface.extent = sigma;
    Pipeline pipeline(photo, o);
    std::vector<Painted> list;
    list.push_back({"<circle cx=\"80\" cy=\"80\" r=\"42\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"});
    pipeline.run(set_of(list));
    list.push_back({"<path d=\"M170 30 L170 145\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"});
    const StrokeSet set = set_of(list);
    const Result& kept = pipeline.run(set);
    const PipelineUpdate& up = pipeline.last_update();
    ASSERT_TRUE(up.local) << "sigma " << sigma;
    if (std::isinf(sigma)) {
      EXPECT_EQ(up.render_pixels, kW * kH);
      EXPECT_TRUE(up.faces_whole_early);
    } else {
      EXPECT_LT(up.render_pixels, kW * kH);
      EXPECT_FALSE(up.faces_whole_early);
    }
    EXPECT_EQ(difference(kept, enhance(photo, set, o)), "") << "sigma " << sigma;
  }
}

TEST(LocalUpdates, TheFinishOfARectangleIsTheWholeFinishThereAndReachesNoFurther) {
  // The surfaces, edges and side map of a run with three edges (rim, bar,
  // square); D rendered raw. finish_depth_rect() on random rectangles gives
  // finish_depth()'s bits there (and the whole photo's flags and counts)
  // and writes nothing else; a change of the raw
  // D / owner in a small block changes the finished D only within
  // finish_reach() of the block.
  namespace cs = cornsweet;
  const photo::Photo photo = scene();
  Options o;
  o.cornsweet.surface.lambda = 2;
  std::vector<Painted> list = {
      {"<circle cx=\"80\" cy=\"80\" r=\"42\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"},
      {"<path d=\"M170 30 L170 145\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"},
      {"<path d=\"M18 140 L62 140\" stroke=\"#00ff00\" stroke-width=\"8\" fill=\"none\"/>"}};
  const Result res = enhance(photo, set_of(list), o);
  const cs::Result& r = res.r;
  ASSERT_GE(r.surfaces.size(), 3u);
  const cs::SideMap sides = cs::side_map(r.curves.curves, r.network, kW, kH);
  const cs::Headroom room = cs::headroom(r.image);
  const cs::ApplyOptions ao = o.cornsweet.apply;
  const cs::DepthImage raw = cs::render_depth(cs::tessellate(r.surfaces), kW, kH);
  cs::DepthImage whole = raw;
  const cs::ApplyStats all = cs::finish_depth(whole, sides, r.surfaces, r.edges, room, ao);
  ASSERT_GT(all.filled + all.wrong_side, 0);  // the stages with a reach did something
  // the whole photo's flags (finish_depth_rect of all of it)
  std::vector<std::uint8_t> all_flags(std::size_t(kW) * kH, 0);
  {
    cs::DepthImage o2;
    o2.D = cs::Plane(kW, kH);
    o2.owner.assign(std::size_t(kW) * kH, -1);
    const cs::ApplyStats st = cs::finish_depth_rect(raw, o2, sides, r.surfaces, r.edges, room, ao, {0, 0, kW, kH}, &all_flags);
    EXPECT_EQ(st.wrong_side, all.wrong_side);
    EXPECT_EQ(st.filled, all.filled);
    EXPECT_EQ(st.guarded, all.guarded);
    long long n[3] = {0, 0, 0};
    for (std::uint8_t g : all_flags) n[0] += g & 1, n[1] += (g >> 1) & 1, n[2] += (g >> 2) & 1;
    EXPECT_EQ(n[0], all.wrong_side);
    EXPECT_EQ(n[1], all.filled);
    EXPECT_EQ(n[2], all.guarded);
    EXPECT_TRUE(same_bits(o2.D.v, whole.D.v));
  }
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> ux(0, kW), uy(0, kH);
  for (int k = 0; k < 30; ++k) {
    int x0 = ux(rng), x1 = ux(rng), y0 = uy(rng), y1 = uy(rng);
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    cs::DepthImage out;
    out.D = cs::Plane(kW, kH, 7.0f);
    out.owner.assign(std::size_t(kW) * kH, 12345);
    std::vector<std::uint8_t> flags(std::size_t(kW) * kH, 0xf0);  // (bits the finish never sets)
    const cs::ApplyStats st =
        cs::finish_depth_rect(raw, out, sides, r.surfaces, r.edges, room, ao, {x0, y0, x1, y1}, k % 2 ? &flags : nullptr);
    long long want[3] = {0, 0, 0};
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const std::uint8_t g = all_flags[std::size_t(y) * kW + x];
        want[0] += g & 1, want[1] += (g >> 1) & 1, want[2] += (g >> 2) & 1;
      }
    EXPECT_EQ(st.wrong_side, want[0]) << "rect " << k;
    EXPECT_EQ(st.filled, want[1]) << "rect " << k;
    EXPECT_EQ(st.guarded, want[2]) << "rect " << k;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const std::size_t i = std::size_t(y) * kW + x;
        const bool in = x >= x0 && x < x1 && y >= y0 && y < y1;
        if (k % 2) ASSERT_EQ(flags[i], in ? all_flags[i] : 0xf0) << "rect " << k << " pixel " << x << ", " << y;
        const float want = in ? whole.D.v[i] : 7.0f;
        ASSERT_EQ(std::memcmp(&out.D.v[i], &want, sizeof want), 0) << "rect " << k << " pixel " << x << ", " << y;
        ASSERT_EQ(out.owner[i], in ? whole.owner[i] : 12345) << "rect " << k << " pixel " << x << ", " << y;
      }
  }
  const int reach = cs::finish_reach(ao);
  int moved = 0;
  for (int k = 0; k < 40; ++k) {
    // a 3 x 3 block near an edge (where the finish does its work): painted by another surface or by none
    const cs::Chain& ch = r.network.chains[static_cast<std::size_t>(k) % r.network.chains.size()];
    const Vec2 p = ch.points[static_cast<std::size_t>(rng()) % ch.points.size()];
    const int bx = std::clamp(static_cast<int>(p.x) + static_cast<int>(rng() % 9) - 4, 1, kW - 2);
    const int by = std::clamp(static_cast<int>(p.y) + static_cast<int>(rng() % 9) - 4, 1, kH - 2);
    cs::DepthImage changed = raw;
    for (int y = by - 1; y <= by + 1; ++y)
      for (int x = bx - 1; x <= bx + 1; ++x) {
        const std::size_t i = std::size_t(y) * kW + x;
        changed.owner[i] = k % 2 ? -1 : static_cast<int>((raw.owner[i] + 1) % static_cast<int>(r.surfaces.size()));
        changed.D.v[i] = k % 2 ? 0.0f : 0.05f * (k % 5);
      }
    cs::finish_depth(changed, sides, r.surfaces, r.edges, room, ao);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const std::size_t i = std::size_t(y) * kW + x;
        if (std::memcmp(&changed.D.v[i], &whole.D.v[i], sizeof(float)) == 0 && changed.owner[i] == whole.owner[i])
          continue;
        const int d = std::max(std::max(bx - 1 - x, x - bx - 1), std::max(by - 1 - y, y - by - 1));
        moved = std::max(moved, d);
        EXPECT_LE(d, reach) << "block at " << bx << ", " << by << " changed pixel " << x << ", " << y;
      }
  }
  // the reach is needed: some change did travel beyond the anti-aliasing's pixel
  EXPECT_GT(moved, 1);
  std::printf("a raw change moved the finished D up to %d px (reach %d)\n", moved, reach);
}

TEST(LocalUpdates, ErasingAnEarlyStrokeRenumbersTheCurvesAndStaysLocal) {
  // the bar's stroke first, then the square's and the rim's; erasing the
  // bar's renumbers the others' curves (and surfaces): they keep their
  // chains, so only the bar's neighbourhood is redone
  const photo::Photo photo = scene();
  Options o;
  o.cornsweet.surface.extent = 20;
  Pipeline pipeline(photo, o);
  std::vector<Painted> list = {
      {"<path d=\"M220 40 L220 140\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"},
      {"<path d=\"M18 140 L62 140\" stroke=\"#00ff00\" stroke-width=\"8\" fill=\"none\"/>"},
      {"<circle cx=\"80\" cy=\"80\" r=\"42\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"}};
  const Result& before = pipeline.run(set_of(list));
  const std::size_t curves = before.r.curves.curves.size();
  ASSERT_GE(curves, 3u);
  list.erase(list.begin());
  const StrokeSet set = set_of(list);
  const Result& kept = pipeline.run(set);
  const PipelineUpdate& up = pipeline.last_update();
  EXPECT_LT(kept.r.curves.curves.size(), curves);  // the bar's curve is gone, the others renumbered
  ASSERT_TRUE(up.local);
  EXPECT_LT(up.render_pixels, kW * kH / 2) << "rendered " << up.render_pixels;
  EXPECT_LT(up.finish_pixels, kW * kH * 3 / 4) << "finished " << up.finish_pixels;
  EXPECT_EQ(difference(kept, enhance(photo, set, o)), "");
}

TEST(LocalUpdates, TheSideMapComputedAlongsideGivesTheSerialRunsBits) {
  // With more than one thread the side map is computed alongside Solution 1,
  // the surfaces and D, and the finish waits for it; with one thread in
  // turn. After each edit (a new edge, a second one, a barrier, sigma, an
  // erased edge) both pipelines give the same bits, and both equal enhance().
  const photo::Photo photo = scene();
  Options serial, parallel;
  serial.cornsweet.threads = 1;
  parallel.cornsweet.threads = 2;
  Pipeline one(photo, serial), two(photo, parallel);
  const bool can = tbb::this_task_arena::max_concurrency() > 1;  // (a one-core machine runs it in turn)
  std::vector<Painted> list;
  int alongside = 0;
  auto step = [&](const char* what) {
    const StrokeSet set = set_of(list);
    const Result& a = one.run(set);
    const PipelineUpdate ua = one.last_update();
    const Result& b = two.run(set);
    const PipelineUpdate& ub = two.last_update();
    EXPECT_FALSE(ua.sides_alongside) << what;
    EXPECT_EQ(ub.sides_alongside, can && ub.chains) << what;  // a new side map only when the curves changed
    alongside += ub.sides_alongside;
    EXPECT_EQ(difference(b, a), "") << what;
    EXPECT_EQ(difference(b, enhance(photo, set, parallel)), "") << what;
  };
  list.push_back({"<circle cx=\"80\" cy=\"80\" r=\"42\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"});
  step("the rim");
  list.push_back({"<path d=\"M220 40 L220 140\" stroke=\"#00ff00\" stroke-width=\"10\" fill=\"none\"/>"});
  step("the bar's right side");
  list.push_back({"<path d=\"M150 30 L150 150\" stroke=\"#ff0000\" stroke-width=\"6\" fill=\"none\"/>"});
  step("a barrier");
  serial.cornsweet.surface.extent = parallel.cornsweet.surface.extent = 25;
  one.set_options(serial), two.set_options(parallel);
  step("sigma 25");
  list.erase(list.begin());
  step("the rim erased");
  if (can) EXPECT_EQ(alongside, 3);
}
