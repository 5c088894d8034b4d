// Multi-resolution edits: file round trip, pin = Condition 1, locality of
// offsets, coarse-to-fine propagation, incremental == full evaluation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "edits/edits_json.h"
#include "edits/evaluator.h"
#include "edits/mesh_file.h"
#include "halfedge/io.h"
#include "subdivide/refine.h"

namespace surf2d {
namespace {

const std::filesystem::path kExamples = std::filesystem::path(SURF2D_SOURCE_DIR) / "examples";

Mesh example(const char* name) { return read_mesh(kExamples / name); }

std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::path(SURF2D_BINARY_DIR) / "test_edits_tmp";
  std::filesystem::create_directories(dir);
  return dir / name;
}

RefineOptions opts(int levels, Scheme scheme = Scheme::Ternary, bool limit = false) {
  RefineOptions o;
  o.levels = levels;
  o.scheme = scheme;
  o.limit = limit;
  o.threads = 1;
  return o;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_same_evaluation(const EditEvaluator& a, const EditEvaluator& b) {
  ASSERT_EQ(a.levels(), b.levels());
  for (int k = 0; k <= a.levels(); ++k) {
    EXPECT_TRUE(same_bits(a.positions(k), b.positions(k))) << "positions of level " << k;
    EXPECT_TRUE(same_bits(a.colors(k), b.colors(k))) << "colours of level " << k;
  }
  const RefinedMesh ra = a.result(), rb = b.result();
  EXPECT_TRUE(same_bits(ra.positions, rb.positions));
  EXPECT_TRUE(same_bits(ra.colors, rb.colors));
}

// An interior vertex of level k: one whose faces close a full fan.
int interior_vertex(const Level& L) {
  for (int v = L.num_vertices - 1; v >= 0; --v)
    if (!L.vert_boundary[v]) return v;
  return -1;
}

TEST(Edits, JsonRoundTripIsExact) {
  Edits e;
  e.scheme = Scheme::Ternary;
  e.space = ColorSpace::Lab;
  VertexEdit a;
  a.move = {0.1, 1.0 / 3.0};
  e.set(1, 7, a);
  VertexEdit b;
  b.color_mode = ColorEditMode::Offset;
  b.color_offset = {std::sqrt(2.0), -1e-17, 12345.678901234567};
  e.set(2, 3, b);
  VertexEdit c;
  c.color_mode = ColorEditMode::Pin;
  c.pin = {1.0f / 3.0f, 0.5f, 0.1f};  // not byte values: written as floats
  c.move = {-2.5, 0};
  e.set(3, 40, c);
  VertexEdit d;
  d.color_mode = ColorEditMode::Pin;
  d.pin = {1.0f, 128 / 255.0f, 0.0f};  // byte values: written as #rrggbb
  e.set(0, 2, d);
  const Edits back = edits_from_json(nlohmann::json::parse(format_edits_json(e)), "test");
  EXPECT_EQ(back, e);
  EXPECT_EQ(edits_from_json(edits_to_json(e), "test"), e);
  EXPECT_NE(format_edits_json(e).find("\"#ff8000\""), std::string::npos);
}

TEST(Edits, RoundTripThroughTheFile) {
  Mesh m = example("grid.gmesh.json");
  Edits e;
  VertexEdit a;
  a.move = {0.3, -1.0 / 7.0};
  a.color_mode = ColorEditMode::Offset;
  a.color_offset = {3.25, -0.1, 1.0 / 3.0};
  e.set(2, 11, a);
  VertexEdit p;
  p.color_mode = ColorEditMode::Pin;
  p.pin = {0.2f, 0.4f, 0.6f};
  e.set(1, 5, p);
  const auto path = temp_path("roundtrip.gmesh.json");
  write_mesh_with_edits(m, e, path);
  const MeshWithEdits back = read_mesh_with_edits(path);
  EXPECT_EQ(back.edits, e);
  EXPECT_EQ(back.mesh.positions, m.positions);
  EXPECT_EQ(back.mesh.colors, m.colors);
  EXPECT_EQ(back.mesh.face_vertices, m.face_vertices);
  EXPECT_EQ(back.mesh.weights, m.weights);
  // Writing what was read gives the same bytes.
  EXPECT_EQ(format_mesh_with_edits(back.mesh, back.edits), format_mesh_with_edits(m, e));
  // A file without edits reads as no edits; the plain reader still reads the mesh.
  const auto plain = temp_path("plain.gmesh.json");
  write_mesh_with_edits(m, Edits{}, plain);
  EXPECT_TRUE(read_mesh_with_edits(plain).edits.empty());
}

TEST(Edits, EditsNeedTheNativeFormat) {
  Mesh m = example("grid.gmesh.json");
  Edits e;
  VertexEdit a;
  a.move = {1, 0};
  e.set(0, 0, a);
  try {
    write_mesh_with_edits(m, e, temp_path("x.obj"));
    FAIL() << "expected ArgumentError";
  } catch (const ArgumentError& err) {
    EXPECT_NE(std::string(err.what()).find("gmesh.json"), std::string::npos) << err.what();
  }
}

TEST(Edits, ThePageRoundTripsAndIsOmittedWhenAbsent) {
  const Mesh m = example("grid.gmesh.json");
  const MeshPage page{-10, 5.5, 1.0 / 3.0 + 200, 120, 793.7007874015749, 1122.5196850393702};
  Edits e;
  VertexEdit a;
  a.move = {0.25, 0};
  e.set(1, 3, a);
  for (const Edits& edits : {Edits{}, e}) {
    const std::string text = format_mesh_with_edits(m, edits, page);
    const MeshWithEdits back = parse_mesh_with_edits(text, FileFormat::Json, "p.gmesh.json");
    ASSERT_TRUE(back.page.has_value());
    EXPECT_EQ(back.page->x0, page.x0);
    EXPECT_EQ(back.page->y0, page.y0);
    EXPECT_EQ(back.page->x1, page.x1);  // (shortest text that reads back exactly)
    EXPECT_EQ(back.page->y1, page.y1);
    EXPECT_EQ(back.page->width_px, page.width_px);
    EXPECT_EQ(back.page->height_px, page.height_px);
    EXPECT_EQ(back.edits, edits);
    EXPECT_EQ(format_mesh_with_edits(back.mesh, back.edits, back.page), text) << "written as read, byte for byte";
  }
  // Without a page the bytes are those of a file from before pages existed.
  EXPECT_EQ(format_mesh_with_edits(m, Edits{}), format_mesh(m, FileFormat::Json));
  EXPECT_FALSE(parse_mesh_with_edits(format_mesh(m, FileFormat::Json), FileFormat::Json, "p").page.has_value());
  // OBJ has no page: writing drops it, reading gives none.
  const auto obj = temp_path("paged.obj");
  write_mesh_with_edits(m, Edits{}, obj, page);
  EXPECT_FALSE(read_mesh_with_edits(obj).page.has_value());
}

TEST(Edits, MalformedPagesNameThePathAndLine) {
  const std::string mesh = format_mesh(example("grid.gmesh.json"), FileFormat::Json);
  auto fails_with = [&](const std::string& page, const std::string& needle) {
    std::string text = mesh.substr(0, mesh.rfind('}'));
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    text += ",\n  \"page\": " + page + "\n}\n";
    const long line = static_cast<long>(std::count(text.begin(), text.end(), '\n')) - 1;
    try {
      parse_mesh_with_edits(text, FileFormat::Json, "f.gmesh.json");
      ADD_FAILURE() << "no error for " << page;
    } catch (const ParseError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(needle), std::string::npos) << what;
      EXPECT_NE(what.find("f.gmesh.json:" + std::to_string(line) + ":"), std::string::npos) << what;
      EXPECT_NE(what.find("or remove it"), std::string::npos) << "says what to do: " << what;
    }
  };
  fails_with(R"([0, 0, 1, 1])", "page: expected an object");
  fails_with(R"({"view": [0, 0, 1, 1], "width": 10})", "missing \"height\"");
  fails_with(R"({"view": [0, 0, 1, 1], "width": 10, "height": 10, "dpi": 96})", "page.dpi");
  fails_with(R"({"view": [0, 0, 1], "width": 10, "height": 10})", "page.view: expected 4 numbers");
  fails_with(R"({"view": [0, "0", 1, 1], "width": 10, "height": 10})", "page.view[1]: expected a number");
  fails_with(R"({"view": [0, 0, 0, 1], "width": 10, "height": 10})", "page.view: the rectangle is empty");
  fails_with(R"({"view": [-1e308, 0, 1e308, 1], "width": 10, "height": 10})", "too large");
  fails_with(R"({"view": [0, 0, 1, 1], "width": 0, "height": 10})", "page.width: the page size must be in (0, 2^20]");
  fails_with(R"({"view": [0, 0, 1, 1], "width": 10, "height": 1e9})", "page.height");
}

TEST(Edits, MalformedEditsNameTheElement) {
  auto fails_with = [](const std::string& text, const std::string& needle) {
    try {
      edits_from_json(nlohmann::json::parse(text), "f.gmesh.json");
      ADD_FAILURE() << "no error for " << text;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("f.gmesh.json"), std::string::npos) << e.what();
    }
  };
  fails_with(R"({"vertices": [{"level": 1, "vertex": 2, "mvoe": [1, 2]}]})", "edits.vertices[0].mvoe");
  fails_with(R"({"vertices": [{"level": -1, "vertex": 2, "move": [1, 2]}]})", "edits.vertices[0].level");
  fails_with(R"({"vertices": [{"level": 1.5, "vertex": 2, "move": [1, 2]}]})", "edits.vertices[0].level");
  fails_with(R"({"vertices": [{"level": 1, "vertex": 2, "pin": "#12", "move": [1, 2]}]})", "pin");
  fails_with(R"({"vertices": [{"level": 1, "vertex": 2, "pin": "#ff0000", "color_offset": [1, 2, 3]}]})", "both");
  fails_with(R"({"vertices": [{"level": 1, "vertex": 2, "move": [1, 2]}, {"level": 1, "vertex": 2, "move": [1, 2]}]})",
             "edits.vertices[1]");
  fails_with(R"({"scheme": "loop", "vertices": []})", "edits.scheme");
  fails_with(R"({"vertices": [{"level": 1, "vertex": 2, "pin": [0, 2, 0]}]})", "outside [0, 1]");
}

TEST(Edits, StaleTargetsAreReportedNotDropped) {
  Mesh m = example("grid.gmesh.json");
  Edits e;
  VertexEdit a;
  a.move = {1, 1};
  e.set(2, 999999, a);
  EditEvaluator eval(m, e, opts(3));
  ASSERT_EQ(eval.problems().size(), 1u);
  EXPECT_NE(eval.problems()[0].find("level 2 vertex 999999"), std::string::npos) << eval.problems()[0];
  EXPECT_EQ(eval.edits(), e);  // kept, so saving does not lose it
  EXPECT_THROW(EditEvaluator(m, e, opts(3), /*strict=*/true), InputError);
  EXPECT_THROW(refine(m, e, opts(3)), InputError);
  Warnings w;
  refine(m, e, opts(3), &w);
  ASSERT_EQ(w.size(), 1u);
  // Evaluating fewer levels than an edit's level is reported as well.
  Edits deep;
  deep.set(3, 0, a);
  EditEvaluator shallow(m, deep, opts(2));
  ASSERT_EQ(shallow.problems().size(), 1u);
  EXPECT_NE(shallow.problems()[0].find("level 3 vertex 0"), std::string::npos);
  // A new edit on a missing target is refused.
  EXPECT_THROW(eval.set_edit(1, eval.topology(1).num_vertices, a), ArgumentError);
  EXPECT_THROW(eval.set_edit(4, 0, a), ArgumentError);
}

TEST(Edits, AnotherSchemesNumberingIsNamedBeforeTheVertexRange) {
  // A ternary level-1 vertex id that catmull-clark's level 1 does not have:
  // the report names the scheme, the cause, not a missing vertex.
  Mesh m = example("grid.gmesh.json");
  RefineOptions ternary = opts(2), cc = opts(2);
  cc.scheme = Scheme::CatmullClark;
  const int ternary_v1 = EditEvaluator(m, {}, ternary).topology(1).num_vertices;
  const int cc_v1 = EditEvaluator(m, {}, cc).topology(1).num_vertices;
  ASSERT_GT(ternary_v1, cc_v1);
  Edits e;
  e.scheme = Scheme::Ternary;
  VertexEdit a;
  a.move = {0.5, 0};
  e.set(1, ternary_v1 - 1, a);
  EditEvaluator eval(m, e, cc);
  ASSERT_EQ(eval.problems().size(), 1u);
  EXPECT_NE(eval.problems()[0].find("numbered for the ternary scheme"), std::string::npos) << eval.problems()[0];
}

TEST(Edits, NoEditsEqualsRefine) {
  for (const char* name : {"grid.gmesh.json", "star.gmesh.json", "mixed.gmesh.json"}) {
    Mesh m = example(name);
    for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
      const RefineOptions o = opts(3, s, /*limit=*/true);
      const RefinedMesh a = refine(m, o), b = refine(m, Edits{}, o);
      EXPECT_TRUE(same_bits(a.positions, b.positions)) << name << " " << to_string(s);
      EXPECT_TRUE(same_bits(a.colors, b.colors)) << name << " " << to_string(s);
      EXPECT_EQ(a.face_vertices, b.face_vertices);
    }
  }
}

TEST(Edits, PinInterpolatesTheLimitColor) {
  Mesh m = example("grid.gmesh.json");
  const Color3 pin{0.9f, 0.1f, 0.3f};
  const auto want = srgb_to_working(pin, m.space);
  for (Scheme scheme : {Scheme::Ternary, Scheme::CatmullClark}) {
    for (int level : {1, 2, 3}) {
      const RefineOptions o = opts(3, scheme, /*limit=*/true);
      EditEvaluator eval(m, Edits{}, o);
      const int v = interior_vertex(eval.topology(level));
      ASSERT_GE(v, 0);
      const auto before = eval.result().colors[v];
      VertexEdit e;
      e.color_mode = ColorEditMode::Pin;
      e.pin = pin;
      eval.set_edit(level, v, e);
      // v keeps its index at finer levels: the limit colour there is the pin.
      const auto after = eval.result().colors[v];
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(after[i], want[i], 1e-9) << to_string(scheme) << " level " << level << " vertex " << v;
        EXPECT_GT(std::abs(before[i] - want[i]) + std::abs(before[(i + 1) % 3] - want[(i + 1) % 3]), 1e-3);
      }
    }
  }
  // Level 0 (ternary): the special first step interpolates the vertex colour.
  EditEvaluator eval(m, Edits{}, opts(3, Scheme::Ternary, true));
  VertexEdit e;
  e.color_mode = ColorEditMode::Pin;
  e.pin = pin;
  eval.set_edit(0, 12, e);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(eval.result().colors[12][i], want[i], 1e-9);
  // ...and only that vertex is recoloured at level 0.
  for (int v = 0; v < m.num_vertices(); ++v)
    if (v != 12) EXPECT_EQ(eval.colors(0)[v], srgb_to_working(m.colors[v], m.space));
}

TEST(Edits, OffsetAtLevelKLeavesCoarserLevelsUntouched) {
  Mesh m = example("star.gmesh.json");
  const EditEvaluator plain(m, Edits{}, opts(3));
  EditEvaluator eval(m, Edits{}, opts(3));
  const int k = 2, v = 5;
  VertexEdit e;
  e.move = {0.75, -0.5};
  e.color_mode = ColorEditMode::Offset;
  e.color_offset = {10, -5, 2.5};
  eval.set_edit(k, v, e);
  for (int l = 0; l < k; ++l) {
    EXPECT_TRUE(same_bits(eval.positions(l), plain.positions(l))) << "level " << l;
    EXPECT_TRUE(same_bits(eval.colors(l), plain.colors(l))) << "level " << l;
  }
  // At level k: exactly the offset at v, nothing elsewhere.
  for (int u = 0; u < eval.topology(k).num_vertices; ++u) {
    if (u == v) continue;
    ASSERT_EQ(eval.positions(k)[u], plain.positions(k)[u]);
    ASSERT_EQ(eval.colors(k)[u], plain.colors(k)[u]);
  }
  EXPECT_EQ(eval.positions(k)[v], plain.positions(k)[v] + e.move);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(eval.colors(k)[v][i], plain.colors(k)[v][i] + e.color_offset[i]);
  EXPECT_EQ(eval.last_update().position_from, k);
  EXPECT_EQ(eval.last_update().color_from, k);
  // The finer level changes around v.
  EXPECT_FALSE(same_bits(eval.colors(k + 1), plain.colors(k + 1)));
}

TEST(Edits, CoarseEditsMoveTheFineDescendants) {
  Mesh m = example("grid.gmesh.json");
  const int v = 12;  // a control vertex: index v at every level is its descendant
  VertexEdit fine;
  fine.move = {0.5, 0.25};
  fine.color_mode = ColorEditMode::Offset;
  fine.color_offset = {0, 8, 0};
  Edits only_fine;
  only_fine.set(2, v, fine);
  const EditEvaluator a(m, only_fine, opts(3));
  Edits both = only_fine;
  VertexEdit coarse;
  coarse.move = {6, -4};
  coarse.color_mode = ColorEditMode::Offset;
  coarse.color_offset = {-20, 0, 0};
  both.set(0, v, coarse);
  const EditEvaluator b(m, both, opts(3));
  Edits only_coarse;
  only_coarse.set(0, v, coarse);
  const EditEvaluator c(m, only_coarse, opts(3));
  // The coarse move carries the fine descendant (levels 1..3) along...
  for (int l = 1; l <= 3; ++l) {
    const Vec2 d = b.positions(l)[v] - a.positions(l)[v];
    EXPECT_GT(d.x, 0.5) << "level " << l;
    EXPECT_LT(d.y, -0.3) << "level " << l;
    EXPECT_LT(b.colors(l)[v][0], a.colors(l)[v][0] - 1) << "level " << l;
  }
  // ...and the fine edit stays an offset on top of whatever the coarse levels give.
  const Vec2 rel = b.positions(2)[v] - c.positions(2)[v];
  EXPECT_NEAR(rel.x, fine.move.x, 1e-12);
  EXPECT_NEAR(rel.y, fine.move.y, 1e-12);
  EXPECT_NEAR(b.colors(2)[v][1] - c.colors(2)[v][1], 8, 1e-12);
}

TEST(Edits, IncrementalEqualsFullEvaluationBitForBit) {
  for (Scheme scheme : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark}) {
    Mesh m = example("mixed.gmesh.json");
    const RefineOptions o = opts(3, scheme, /*limit=*/true);
    EditEvaluator inc(m, Edits{}, o);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int step = 0; step < 24; ++step) {
      const int level = static_cast<int>(rng() % 4);
      const int v = static_cast<int>(rng() % inc.topology(level).num_vertices);
      VertexEdit e = inc.edits().get(level, v);
      switch (rng() % 5) {
        case 0: e.move = e.move + Vec2{u(rng), u(rng)}; break;
        case 1: e = color_edit(inc, level, v, {0.5f + 0.4f * float(u(rng)), 0.3f, 0.8f}, ColorEditMode::Offset); break;
        case 2: e = color_edit(inc, level, v, {0.1f, 0.9f, 0.5f + 0.4f * float(u(rng))}, ColorEditMode::Pin); break;
        case 3: e = VertexEdit{}; break;
        case 4: {
          const Level& L0 = inc.topology(0);
          const int ed = static_cast<int>(rng() % L0.num_edges());
          const int a = L0.edge_verts[2 * ed], b = L0.edge_verts[2 * ed + 1];
          inc.set_weight(a, b, clamp_weight(inc.control(), a, b, 0.2 + 1.6 * std::abs(u(rng))));
          break;
        }
      }
      inc.set_edit(level, v, e);
      const EditEvaluator full(inc.control(), inc.edits(), o);
      SCOPED_TRACE(to_string(scheme) + " step " + std::to_string(step));
      expect_same_evaluation(inc, full);
    }
  }
}

TEST(Edits, ColorEditOffsetReachesTheColorAtItsLevel) {
  Mesh m = example("grid.gmesh.json");
  EditEvaluator eval(m, Edits{}, opts(3));
  const Color3 target{0.25f, 0.5f, 0.75f};
  const auto want = srgb_to_working(target, m.space);
  const VertexEdit e = color_edit(eval, 2, 30, target, ColorEditMode::Offset);
  EXPECT_EQ(e.color_mode, ColorEditMode::Offset);
  eval.set_edit(2, 30, e);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(eval.colors(2)[30][i], want[i], 1e-9);
}

TEST(Edits, WeightsAreChecked) {
  Mesh m = example("grid.gmesh.json");
  // grid has d(13 -> 12) = 0.4, so d(12 -> 13) may be at most 1.6.
  EXPECT_DOUBLE_EQ(max_weight(m, 12, 13), 1.6);
  EXPECT_DOUBLE_EQ(clamp_weight(m, 12, 13, 1.9), 1.6);
  EXPECT_DOUBLE_EQ(clamp_weight(m, 12, 13, -1), 0.0);
  EXPECT_THROW(set_weight_checked(m, 12, 13, 1.7), ArgumentError);
  EXPECT_THROW(set_weight_checked(m, 0, 24, 1.0), ArgumentError);  // not an edge
  EXPECT_THROW(set_weight_checked(m, 12, 13, std::nan("")), ArgumentError);
  set_weight_checked(m, 12, 13, 1.6);
  EXPECT_EQ(m.weight(12, 13), 1.6);
  // Through the evaluator: positions of level 1 follow, colours do not change.
  EditEvaluator eval(example("grid.gmesh.json"), Edits{}, opts(2));
  const auto colors = eval.colors(2);
  const auto positions = eval.positions(1);
  eval.set_weight(12, 13, 1.5);
  EXPECT_FALSE(same_bits(eval.positions(1), positions));
  EXPECT_TRUE(same_bits(eval.colors(2), colors));
  EXPECT_EQ(eval.control().weight(12, 13), 1.5);
}

}  // namespace
}  // namespace surf2d
