#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include "halfedge/io.h"
#include "halfedge/validate.h"
#include "tests/meshes/meshes.h"

using namespace surf2d;
namespace fs = std::filesystem;

namespace {

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("surf2d_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path file(const std::string& name, std::string_view content) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Parses `content` as file `name` and returns the ParseError message.
std::string parse_error(const TempDir& dir, const std::string& name, std::string_view content) {
  const fs::path p = dir.file(name, content);
  try {
    parse_mesh(p);
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), p.string());
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << name << ": no exception";
  return {};
}

template <class T>
bool bit_equal(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

void expect_identical(const Mesh& a, const Mesh& b, bool extras) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  for (int v = 0; v < a.num_vertices(); ++v) {
    EXPECT_TRUE(bit_equal(a.positions[v].x, b.positions[v].x)) << "vertex " << v << " x " << a.positions[v].x << " " << b.positions[v].x;
    EXPECT_TRUE(bit_equal(a.positions[v].y, b.positions[v].y)) << "vertex " << v;
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(bit_equal(a.colors[v][k], b.colors[v][k])) << "vertex " << v << " channel " << k << ": "
                                                             << a.colors[v][k] << " vs " << b.colors[v][k];
  }
  EXPECT_EQ(a.face_offsets, b.face_offsets);
  EXPECT_EQ(a.face_vertices, b.face_vertices);
  if (extras) {
    EXPECT_EQ(a.weights, b.weights);
    EXPECT_EQ(a.sharpness, b.sharpness);
    EXPECT_EQ(a.space, b.space);
  }
}

Mesh rich_mesh() {
  Mesh m = test::irregular_disc();
  m.positions[3].x = -0.0;
  m.positions[0].y = 1e-300;
  m.positions[6].x = 123456789.123456789;
  m.positions[7].y = std::nextafter(2.0, 3.0);
  m.colors[2] = {std::nextafter(0.5f, 1.0f), 1.0f / 3.0f, 0.0f};
  m.colors[4] = {static_cast<float>(7 / 255.0), 1.0f, 0.0f};  // exact bytes -> hex
  m.set_weight(0, 1, 0.1);
  m.set_weight(1, 0, 1.5);
  m.set_weight(4, 5, 1.0 / 3.0);
  m.set_sharpness(0, 1, kInfiniteSharpness);
  m.set_sharpness(4, 7, 1.5);
  m.space = ColorSpace::SRGB;
  return m;
}

}  // namespace

TEST(Io, FormatFromPath) {
  EXPECT_EQ(format_from_path("a/b.gmesh.json"), FileFormat::Json);
  EXPECT_EQ(format_from_path("x.JSON"), FileFormat::Json);
  EXPECT_EQ(format_from_path("x.obj"), FileFormat::Obj);
  EXPECT_EQ(format_from_path("x.Ply"), FileFormat::Ply);
  EXPECT_EQ(format_from_path("x.off"), FileFormat::Off);
  EXPECT_THROW(format_from_path("x.stl"), ArgumentError);
  EXPECT_THROW(format_from_path("noext"), ArgumentError);
}

TEST(Io, RoundTripEveryFormat) {
  TempDir dir;
  const Mesh m = rich_mesh();
  struct Case {
    const char* name;
    WriteOptions options;
    bool extras;
  };
  for (const Case& c : {Case{"m.gmesh.json", {}, true}, Case{"m.obj", {}, false}, Case{"m.ply", {false}, false},
                        Case{"m.ply", {true}, false}, Case{"m.off", {}, false}}) {
    SCOPED_TRACE(std::string(c.name) + (c.options.ply_binary ? " binary" : ""));
    const fs::path p = dir.path() / c.name;
    write_mesh(m, p, c.options);
    Warnings w;
    const Mesh back = read_mesh(p, &w);
    EXPECT_TRUE(w.empty()) << (w.empty() ? "" : w[0]);
    expect_identical(m, back, c.extras);
    // Writing what was read gives the same bytes.
    EXPECT_EQ(format_mesh(back, format_from_path(p), c.options), format_mesh(m, format_from_path(p), c.options));
  }
}

TEST(Io, RoundTripRandomMeshes) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int iter = 0; iter < 10; ++iter) {
    Mesh m = test::shuffled_grid(rng, 1 + rng() % 5, 1 + rng() % 5, true, false);
    for (auto& p : m.positions) p = {p.x * u(rng), p.y + u(rng) * 1e-7};
    std::uniform_real_distribution<double> w(0, 2);
    m.set_weight(m.face(0)[0], m.face(0)[1], w(rng));
    for (FileFormat f : {FileFormat::Json, FileFormat::Obj, FileFormat::Ply, FileFormat::Off})
      for (bool binary : {false, true}) {
        const std::string text = format_mesh(m, f, {binary});
        const Mesh back = parse_mesh_string(text, f, "random");
        expect_identical(m, back, f == FileFormat::Json);
      }
  }
}

TEST(Io, JsonHandWritten) {
  const char* text = R"({
    "format": "surf2d-gradient-mesh", "version": 1,
    "vertices": [
      {"xy": [0, 0], "rgb": "#ff0000"},
      {"xy": [1, 0], "rgb": [0.5, 0.25, 1.0]},
      {"xy": [1.5, 1], "rgb": "#0f0"},
      {"xy": [0, 1], "rgb": [0, 0, 1]}
    ],
    "faces": [[0, 1, 2, 3]],
    "weights": [{"from": 0, "to": 1, "d": 0.25}],
    "sharpness": [{"edge": [1, 0], "s": "inf"}, {"edge": [2, 3], "s": 0.5}],
    "comment": "hand written"
  })";
  Mesh m = parse_mesh_string(text, FileFormat::Json, "hand.json");
  EXPECT_EQ(m.space, ColorSpace::Lab);  // default
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.colors[0], (Color3{1, 0, 0}));
  EXPECT_EQ(m.colors[1], (Color3{0.5f, 0.25f, 1.0f}));
  EXPECT_EQ(m.colors[2], (Color3{0, 1, 0}));
  EXPECT_EQ(m.positions[2], (Vec2{1.5, 1}));
  EXPECT_EQ(m.weight(0, 1), 0.25);
  EXPECT_EQ(m.weight(1, 0), kDefaultWeight);
  EXPECT_EQ(m.edge_sharpness(0, 1), kInfiniteSharpness);
  EXPECT_EQ(m.edge_sharpness(3, 2), 0.5);
  EXPECT_NO_THROW(validate(m, "hand.json"));
}

TEST(Io, JsonWriterUsesHexForByteColors) {
  Mesh m;
  m.add_vertex({0, 0}, {1, 0, static_cast<float>(128 / 255.0)});
  m.add_vertex({1, 0}, {0.5f, 0, 0});
  m.add_vertex({0, 1}, {0, 0, 0});
  m.add_face({0, 1, 2});
  const std::string text = format_mesh(m, FileFormat::Json);
  EXPECT_HAS(text, "\"rgb\": \"#ff0080\"");
  EXPECT_HAS(text, "\"rgb\": [0.5, 0, 0]");
  EXPECT_HAS(text, "\"rgb\": \"#000000\"");
  EXPECT_HAS(text, "\"version\": 1");
  EXPECT_HAS(text, "\"color_space\": \"lab\"");
}

TEST(Io, JsonErrors) {
  TempDir dir;
  const std::string head = R"({"format": "surf2d-gradient-mesh", "version": 1, )";
  std::string e = parse_error(dir, "syntax.json", "{\n  \"format\": \"surf2d-gradient-mesh\",\n  \"version\": 1,,\n}");
  EXPECT_HAS(e, "syntax.json:3:");
  EXPECT_HAS(e, "invalid JSON");
  e = parse_error(dir, "key.json", head + R"("vertices": [], "faces": [], "edits": []})");
  EXPECT_HAS(e, "unknown key \"edits\"");
  e = parse_error(dir, "newer.json", R"({"format": "surf2d-gradient-mesh", "version": 2, "vertices": [], "faces": []})");
  EXPECT_HAS(e, "format version 2");
  EXPECT_HAS(e, "upgrade");
  e = parse_error(dir, "noversion.json", R"({"format": "surf2d-gradient-mesh", "vertices": [], "faces": []})");
  EXPECT_HAS(e, "version");
  e = parse_error(dir, "format.json", R"({"format": "other", "version": 1, "vertices": [], "faces": []})");
  EXPECT_HAS(e, "format");
  const std::string verts = R"("vertices": [{"xy": [0, 0], "rgb": "#fff"}, {"xy": [1, 0], "rgb": "#fff"}, )";
  e = parse_error(dir, "xy.json", head + verts + R"({"xy": [1], "rgb": "#fff"}], "faces": [[0, 1, 2]]})");
  EXPECT_HAS(e, "vertices[2].xy");
  e = parse_error(dir, "xyt.json", head + verts + R"({"xy": [1, "a"], "rgb": "#fff"}], "faces": [[0, 1, 2]]})");
  EXPECT_HAS(e, "vertices[2].xy[1]");
  e = parse_error(dir, "hex.json", head + verts + R"({"xy": [1, 1], "rgb": "#ffgg00"}], "faces": [[0, 1, 2]]})");
  EXPECT_HAS(e, "vertices[2].rgb");
  e = parse_error(dir, "vkey.json", head + verts + R"({"xy": [1, 1], "rgb": "#fff", "z": 0}], "faces": [[0, 1, 2]]})");
  EXPECT_HAS(e, "vertices[2].z");
  const std::string v3 = verts + R"({"xy": [1, 1], "rgb": "#fff"}], )";
  e = parse_error(dir, "face.json", head + v3 + R"("faces": [[0, 1, 2], [0, 1, 3]]})");
  EXPECT_HAS(e, "faces[1][2]");
  EXPECT_HAS(e, "out of range");
  e = parse_error(dir, "facef.json", head + v3 + R"("faces": [[0, 1.5, 2]]})");
  EXPECT_HAS(e, "faces[0][1]");
  e = parse_error(dir, "w.json", head + v3 + R"("faces": [[0, 1, 2]], "weights": [{"from": 0, "to": 9, "d": 1}]})");
  EXPECT_HAS(e, "weights[0].to");
  e = parse_error(dir, "wd.json", head + v3 + R"("faces": [[0, 1, 2]], "weights": [{"from": 0, "to": 1, "d": 1}, {"from": 0, "to": 1, "d": 0.5}]})");
  EXPECT_HAS(e, "weights[1]");
  EXPECT_HAS(e, "duplicate");
  e = parse_error(dir, "s.json", head + v3 + R"("faces": [[0, 1, 2]], "sharpness": [{"edge": [0, 1], "s": "sharp"}]})");
  EXPECT_HAS(e, "sharpness[0].s");
  e = parse_error(dir, "cs.json", head + R"("color_space": "hsv", )" + v3 + R"("faces": [[0, 1, 2]]})");
  EXPECT_HAS(e, "color_space");
  e = parse_error(dir, "nofaces.json", head + v3 + R"("faces": []})");
  EXPECT_HAS(e, "no faces");
  // Semantic errors name the line of the offending value and its JSON path.
  e = parse_error(dir, "lines.json",
                  "{\n  \"format\": \"surf2d-gradient-mesh\",\n  \"version\": 1,\n  \"vertices\": [\n"
                  "    {\"xy\": [0, 0], \"rgb\": \"#fff\"},\n    {\"xy\": [1, 0], \"rgb\": \"#fff\"},\n"
                  "    {\"xy\": [0,\n            \"1\"], \"rgb\": \"#fff\"}\n  ],\n  \"faces\": [[0, 1, 2]]\n}\n");
  EXPECT_HAS(e, "lines.json:8: vertices[2].xy[1]: expected a number");
  e = parse_error(dir, "lines2.json",
                  "{\"format\": \"surf2d-gradient-mesh\", \"version\": 1,\n\"vertices\": [{\"xy\": [0, 0], \"rgb\": \"#fff\"}],\n"
                  "\"faces\": [\n[0, 0, 0],\n[0, 5, 0]]}");
  EXPECT_HAS(e, "lines2.json:5: faces[1][1]: vertex index 5 out of range");
  e = parse_error(dir, "lines3.json", "{\"format\": \"surf2d-gradient-mesh\",\n\"version\": 1,\n\n \"edits\": {}}");
  EXPECT_HAS(e, "lines3.json:4: edits: unknown key");
  // A key that is not a plain name is quoted in the path (it could read as
  // an index or a member chain), and the line is still found.
  e = parse_error(dir, "odd.json",
                  "{\"format\": \"surf2d-gradient-mesh\", \"version\": 1,\n\n\"vertices[0].nan\": 1}");
  EXPECT_HAS(e, "odd.json:3: [\"vertices[0].nan\"]: unknown key \"vertices[0].nan\"");
  e = parse_error(dir, "array.json", "[1, 2]");
  EXPECT_HAS(e, "expected a JSON object");
}

TEST(Io, EmptyAndFacelessFiles) {
  TempDir dir;
  for (const char* name : {"e.json", "e.obj", "e.ply", "e.off"}) {
    EXPECT_HAS(parse_error(dir, name, ""), "empty");
    EXPECT_HAS(parse_error(dir, std::string("ws_") + name, " \n\t\n"), "empty");
  }
  EXPECT_HAS(parse_error(dir, "nf.obj", "v 0 0 0 1 1 1\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\n"), "no faces");
  EXPECT_HAS(parse_error(dir, "nf.off", "COFF\n3 0 0\n0 0 0 1 1 1\n1 0 0 1 1 1\n0 1 0 1 1 1\n"), "no faces");
  EXPECT_HAS(parse_error(dir, "nf.ply",
                         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                         "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 0\n"
                         "property list uchar int vertex_indices\nend_header\n0 0 1 2 3\n"),
             "no faces");
}

TEST(Io, MissingFileIsIoError) {
  EXPECT_THROW(parse_mesh("/nonexistent/dir/x.obj"), IoError);
  TempDir dir;
  fs::create_directories(dir.path() / "d.obj");
  EXPECT_THROW(parse_mesh(dir.path() / "d.obj"), IoError);
}

TEST(Io, ObjReading) {
  const char* text =
      "# comment\nmtllib x.mtl\no thing\n"
      "v 0 0 0 255 0 0\nv 1 0 0 0 255 0\nvt 0 0\nvn 0 0 1\n"
      "v 1 1 0 0 0 255   # trailing comment\n\tv 0 1 0 128 128 128\n"
      "g group\nusemtl m\ns off\n"
      "f 1/1/1 2/1/1 3//1 -1\n";
  const Mesh m = parse_mesh_string(text, FileFormat::Obj, "a.obj");
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(m.colors[0], (Color3{1, 0, 0}));  // 0..255 detected
  EXPECT_EQ(m.colors[3][0], static_cast<float>(128 / 255.0));
  // Floats in 0..1, 2D vertices.
  const Mesh f = parse_mesh_string("v 0 0 0 0.5 0.5 0.5\nv 1 0 0 1 0 0\nv 0 1 0 0 1 1\nf 1 2 3\n", FileFormat::Obj, "b.obj");
  EXPECT_EQ(f.colors[0], (Color3{0.5f, 0.5f, 0.5f}));
  EXPECT_EQ(f.positions[1], (Vec2{1, 0}));
  // A UTF-8 byte order mark is skipped.
  const Mesh bom = parse_mesh_string("\xEF\xBB\xBFv 0 0 0 1 1 1\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n", FileFormat::Obj, "bom.obj");
  EXPECT_EQ(bom.num_faces(), 1);
  // Constant non-zero z: dropped with a warning.
  Warnings w;
  const Mesh z = parse_mesh_string("v 0 0 3 1 1 1\nv 1 0 3 1 1 1\nv 0 1 3 1 1 1\nf 1 2 3\n", FileFormat::Obj, "z.obj", &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_HAS(w[0], "z = 3");
  EXPECT_EQ(z.positions[2], (Vec2{0, 1}));
}

TEST(Io, ObjErrors) {
  TempDir dir;
  const std::string v3 = "v 0 0 0 1 1 1\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\n";
  std::string e = parse_error(dir, "num.obj", "v 0 0 0 1 1 1\nv 1.0abc 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n");
  EXPECT_HAS(e, "num.obj:2:");
  EXPECT_HAS(e, "'1.0abc'");
  EXPECT_HAS(parse_error(dir, "nan.obj", "v 0 0 0 1 1 1\nv 1 0 0 1 1 1\nv nan 1 0 1 1 1\nf 1 2 3\n"), "nan.obj:3: malformed number 'nan'");
  EXPECT_HAS(parse_error(dir, "inf.obj", "v 0 0 0 1 1 1\nv inf 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n"), "inf.obj:2:");
  EXPECT_HAS(parse_error(dir, "big.obj", "v 0 0 0 1 1 1\nv 1e999 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n"), "big.obj:2:");
  EXPECT_HAS(parse_error(dir, "zero.obj", v3 + "f 1 2 3\nf 0 1 2\n"), "zero.obj:5: face index 0");
  EXPECT_HAS(parse_error(dir, "range.obj", v3 + "f 1 2 4\n"), "range.obj:4: face index 4 out of range");
  EXPECT_HAS(parse_error(dir, "rel.obj", v3 + "f -1 -2 -4\n"), "rel.obj:4: relative face index -4");
  EXPECT_HAS(parse_error(dir, "tok.obj", v3 + "f 1 2 3x\n"), "tok.obj:4: malformed face index '3x'");
  EXPECT_HAS(parse_error(dir, "count.obj", "v 0 0 0 1 1\n"), "count.obj:1:");
  EXPECT_HAS(parse_error(dir, "nocol.obj", "v 0 0\nv 1 0\nv 0 1\nf 1 2 3\n"), "nocol.obj:1: no vertex colours");
  EXPECT_HAS(parse_error(dir, "mixed.obj", "v 0 0 0 1 1 1\nv 1 0 0\nv 0 1 0 1 1 1\nf 1 2 3\n"), "mixed.obj:2: vertex without a colour");
  EXPECT_HAS(parse_error(dir, "z.obj", "v 0 0 0 1 1 1\nv 1 0 0 1 1 1\nv 0 1 0.5 1 1 1\nf 1 2 3\n"), "z.obj:3: vertex 3 has z = 0.5 but vertex 1 has z = 0");
  EXPECT_HAS(parse_error(dir, "kw.obj", v3 + "curv 0 1\nf 1 2 3\n"), "kw.obj:4: unsupported OBJ statement 'curv'");
}

TEST(Io, OffReading) {
  // Counts on the header line, comments, integer colours on one line, float
  // colours (rgba) on another, face colours after the indices.
  const char* text =
      "COFF 4 2 0 # counts here\n"
      "# a comment line\n\n"
      "0 0 0 255 0 0\n"
      "1 0 0 0.5 0.25 1.0 1.0\n"
      "1 1 0 0 0 255 255\n"
      "0 1 0 1.0 1.0 1.0\n"
      "3 0 1 2 255 0 0\n"
      "3 0 2 3\n";
  const Mesh m = parse_mesh_string(text, FileFormat::Off, "a.off");
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.colors[0], (Color3{1, 0, 0}));
  EXPECT_EQ(m.colors[1], (Color3{0.5f, 0.25f, 1.0f}));
  EXPECT_EQ(m.colors[2], (Color3{0, 0, 1}));
  EXPECT_EQ(m.colors[3], (Color3{1, 1, 1}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
  // Plain OFF header, counts on the next line, colours on the vertex lines.
  const Mesh o = parse_mesh_string("OFF\n3 1 0\n0 0 0 1 1 1\n1 0 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n", FileFormat::Off, "b.off");
  EXPECT_EQ(o.colors[0], (Color3{static_cast<float>(1 / 255.0), static_cast<float>(1 / 255.0), static_cast<float>(1 / 255.0)}));
}

TEST(Io, OffErrors) {
  TempDir dir;
  const std::string v3 = "COFF\n3 1 0\n0 0 0 1 1 1\n1 0 0 1 1 1\n0 1 0 1 1 1\n";
  EXPECT_HAS(parse_error(dir, "magic.off", "NOFF\n3 1 0\n"), "magic.off:1: unsupported OFF variant 'NOFF'");
  EXPECT_HAS(parse_error(dir, "notoff.off", "hello\n"), "notoff.off:1:");
  EXPECT_HAS(parse_error(dir, "count.off", "COFF\n3 x 0\n"), "count.off:2: malformed face count 'x'");
  EXPECT_HAS(parse_error(dir, "short.off", "COFF\n5 1 0\n0 0 0 1 1 1\n1 0 0 1 1 1\n"), "vertex 2 is missing");
  EXPECT_HAS(parse_error(dir, "absurd.off", "COFF\n1000000000000 1 0\n0 0 0 1 1 1\n"), "absurd.off:2: vertex count 1000000000000 exceeds");
  EXPECT_HAS(parse_error(dir, "hugev.off", "COFF\n100000000 1 0\n0 0 0 1 1 1\n"), "vertex 1 is missing");
  EXPECT_HAS(parse_error(dir, "hugef.off", v3 + "100000000 0 1 2\n"), "hugef.off:6: face 0 has 100000000 vertices; surf2d reads faces of at most");
  EXPECT_HAS(parse_error(dir, "fewer.off", v3 + "4 0 1 2\n"), "fewer.off:6: face 0 claims 4 vertices but lists 3");
  EXPECT_HAS(parse_error(dir, "range.off", v3 + "3 0 1 3\n"), "range.off:6: face 0: vertex index 3 out of range");
  EXPECT_HAS(parse_error(dir, "num.off", "COFF\n3 1 0\n0 0 0 1 1 1\n1 0x 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n"), "num.off:4: malformed number '0x'");
  EXPECT_HAS(parse_error(dir, "nocol.off", "COFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "nocol.off:3:");
  EXPECT_HAS(parse_error(dir, "plain.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "plain.off:3: no vertex colours");
  EXPECT_HAS(parse_error(dir, "ncol.off", "COFF\n3 1 0\n0 0 0 1 1\n"), "ncol.off:3:");
  EXPECT_HAS(parse_error(dir, "extra.off", v3 + "3 0 1 2\n3 0 1 2\n"), "extra.off:7: unexpected data");
  EXPECT_HAS(parse_error(dir, "z.off", "COFF\n3 1 0\n0 0 0 1 1 1\n1 0 1 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n"), "z.off:4: vertex 1 has z = 1");
}

namespace {

const std::string kPlyHead =
    "ply\nformat ascii 1.0\ncomment test\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
    "property list uchar int vertex_indices\nend_header\n";

}  // namespace

TEST(Io, PlyAsciiWithExtraProperties) {
  const char* text =
      "ply\nformat ascii 1.0\nobj_info x\n"
      "element vertex 3\nproperty double x\nproperty list uchar float extra\nproperty double y\nproperty float z\n"
      "property float quality\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
      "element face 1\nproperty uchar flags\nproperty list int uint vertex_index\nproperty list uchar float texcoord\n"
      "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
      "end_header\n"
      "0 2 9 9 0 0 0.5 255 0 0 255\n"
      "1 0 0 0 0.5 0 255 0 255\n"
      "1 1 7 1 0 0.5 0 0 255 255\n"
      "7 3 0 1 2 2 0.5 0.5\n"
      "0 1\n1 2\n";
  const Mesh m = parse_mesh_string(text, FileFormat::Ply, "a.ply");
  ASSERT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.positions[2], (Vec2{1, 1}));
  EXPECT_EQ(m.colors[0], (Color3{1, 0, 0}));
  EXPECT_EQ(m.colors[2], (Color3{0, 0, 1}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2}));
}

namespace {

// Big-endian binary PLY built by hand: vertex x y (float) + skipped short + rgb
// (float), faces with an int count, plus an unknown element with a list.
std::string big_endian_ply(bool truncate) {
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property short s\nproperty float red\nproperty float green\nproperty float blue\n"
      "element junk 1\nproperty list uchar double values\n"
      "element face 1\nproperty list int int vertex_indices\nend_header\n";
  auto put = [&](auto v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    if constexpr (std::endian::native == std::endian::little)
      for (size_t i = 0; i < sizeof v / 2; ++i) std::swap(b[i], b[sizeof v - 1 - i]);
    s.append(reinterpret_cast<const char*>(b), sizeof v);
  };
  const float xy[3][2] = {{0, 0}, {2, 0}, {0, 2}};
  for (int v = 0; v < 3; ++v) {
    put(xy[v][0]);
    put(xy[v][1]);
    put(static_cast<int16_t>(-5));
    put(0.25f * v);
    put(0.5f);
    put(1.0f);
  }
  put(static_cast<uint8_t>(2));
  put(1.5);
  put(2.5);
  put(static_cast<int32_t>(3));
  put(static_cast<int32_t>(0));
  put(static_cast<int32_t>(1));
  put(static_cast<int32_t>(2));
  if (truncate) s.resize(s.size() - 3);
  return s;
}

}  // namespace

TEST(Io, PlyBigEndian) {
  const Mesh m = parse_mesh_string(big_endian_ply(false), FileFormat::Ply, "be.ply");
  ASSERT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.positions[1], (Vec2{2, 0}));
  EXPECT_EQ(m.colors[2], (Color3{0.5f, 0.5f, 1.0f}));
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2}));
}

TEST(Io, PlyErrors) {
  TempDir dir;
  EXPECT_HAS(parse_error(dir, "magic.ply", "plx\n"), "magic.ply:1: not a PLY file");
  std::string bad_type = kPlyHead;
  bad_type.replace(bad_type.find("property float y"), 16, "property real y");
  EXPECT_HAS(parse_error(dir, "type.ply", bad_type + "0 0 1 1 1\n"), "type.ply:6: unknown property type 'real'");
  EXPECT_HAS(parse_error(dir, "noend.ply", "ply\nformat ascii 1.0\nelement vertex 0\n"), "no 'end_header'");
  EXPECT_HAS(parse_error(dir, "fmt.ply", "ply\nformat ebcdic 1.0\nend_header\n"), "fmt.ply:2: unknown PLY format");
  EXPECT_HAS(parse_error(dir, "num.ply", kPlyHead + "0 0 1 1 1\n1 0.5x 1 1 1\n0 1 1 1 1\n3 0 1 2\n"), "num.ply:14: malformed number '0.5x'");
  EXPECT_HAS(parse_error(dir, "uchar.ply", kPlyHead + "0 0 1 1 1\n1 0 1 256 1\n0 1 1 1 1\n3 0 1 2\n"), "uchar.ply:14: integer '256' out of range");
  EXPECT_HAS(parse_error(dir, "range.ply", kPlyHead + "0 0 1 1 1\n1 0 1 1 1\n0 1 1 1 1\n3 0 1 3\n"), "range.ply:16: face 0: vertex index 3 out of range");
  EXPECT_HAS(parse_error(dir, "ends.ply", kPlyHead + "0 0 1 1 1\n1 0 1 1 1\n0 1 1 1 1\n3 0 1\n"), "the file ends inside face 0 of 1");
  EXPECT_HAS(parse_error(dir, "extra.ply", kPlyHead + "0 0 1 1 1\n1 0 1 1 1\n0 1 1 1 1\n3 0 1 2\n9\n"), "extra.ply:17: unexpected data");
  std::string nocol = kPlyHead;
  nocol.erase(nocol.find("property uchar red"), std::string("property uchar red\nproperty uchar green\nproperty uchar blue\n").size());
  EXPECT_HAS(parse_error(dir, "nocol.ply", nocol + "0 0\n1 0\n0 1\n3 0 1 2\n"), "nocol.ply:4: no vertex colours");
  std::string twice = kPlyHead;
  twice.replace(twice.find("element face 1"), 14, "element vertex 1");
  EXPECT_HAS(parse_error(dir, "twice.ply", twice), "twice.ply:10: element 'vertex' is declared twice");
  // Absurd counts are refused before anything is allocated.
  std::string huge = kPlyHead;
  huge.replace(huge.find("element vertex 3"), 16, "element vertex 1000000000000");
  EXPECT_HAS(parse_error(dir, "huge.ply", huge + "0 0 1 1 1\n"), "huge.ply:4: element count exceeds");
  std::string many = kPlyHead;
  many.replace(many.find("element vertex 3"), 16, "element vertex 100000000");
  EXPECT_HAS(parse_error(dir, "many.ply", many + "0 0 1 1 1\n"), "many.ply:4: the header declares 100000000 'vertex' elements");
  EXPECT_HAS(parse_error(dir, "list.ply", kPlyHead + "0 0 1 1 1\n1 0 1 1 1\n0 1 1 1 1\n255 0 1 2\n"), "the file ends inside face 0 of 1");
  std::string intlist = kPlyHead;
  intlist.replace(intlist.find("list uchar int"), 14, "list int int");
  EXPECT_HAS(parse_error(dir, "bigl.ply", intlist + "0 0 1 1 1\n1 0 1 1 1\n0 1 1 1 1\n2000000000 0 1 2\n"), "bigl.ply:16: face 0 of 1: list 'vertex_indices' claims 2000000000 entries");
  // Truncated binary data.
  const std::string t = parse_error(dir, "trunc.ply", big_endian_ply(true));
  EXPECT_HAS(t, "truncated binary data: face 0 of 1");
  // Truncated in the vertices.
  Mesh m = test::irregular_disc();
  std::string bin = format_mesh(m, FileFormat::Ply, {true});
  bin.resize(bin.find("end_header\n") + 11 + 5 * 36 + 10);
  EXPECT_HAS(parse_error(dir, "truncv.ply", bin), "data ends before vertex 5");
}

TEST(Io, PlyBinaryAbsurdListCount) {
  TempDir dir;
  Mesh m = test::irregular_disc();
  std::string bin = format_mesh(m, FileFormat::Ply, {true});
  // Make the first face claim 200 indices (uchar count right after the vertices).
  const size_t body = bin.find("end_header\n") + 11;
  bin[body + 12 * 36] = static_cast<char>(200);
  EXPECT_HAS(parse_error(dir, "abs.ply", bin), "truncated binary data");
}

TEST(Io, WriteMeshIsAtomic) {
  TempDir dir;
  const Mesh m = test::irregular_disc();
  const fs::path p = dir.path() / "m.obj";
  write_mesh(m, p);
  const std::string before = format_mesh(m, FileFormat::Obj);
  Mesh bad = m;
  bad.positions[0].x = NAN;
  EXPECT_THROW(write_mesh(bad, p), ArgumentError);
  std::ifstream in(p);
  const std::string now((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(now, before);
  EXPECT_THROW(write_mesh(m, dir.path() / "missing" / "m.obj"), IoError);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
}

// Mutated files never crash the readers or escape as anything but surf2d errors.
TEST(Io, MutatedFilesGiveCleanErrors) {
  std::mt19937 rng(11);
  const Mesh m = rich_mesh();
  const char junk[] = "0123456789 -+.eE#/\n\t{}[]\",:xnafv";
  for (FileFormat f : {FileFormat::Json, FileFormat::Obj, FileFormat::Ply, FileFormat::Off})
    for (bool binary : {false, true}) {
      if (binary && f != FileFormat::Ply) continue;
      const std::string original = format_mesh(m, f, {binary});
      for (int iter = 0; iter < 400; ++iter) {
        std::string s = original;
        const int edits = 1 + rng() % 4;
        for (int e = 0; e < edits && !s.empty(); ++e) {
          const size_t pos = rng() % s.size();
          switch (rng() % 4) {
            case 0: s[pos] = junk[rng() % (sizeof junk - 1)]; break;
            case 1: s.erase(pos, 1 + rng() % 8); break;
            case 2: s.insert(pos, 1, junk[rng() % (sizeof junk - 1)]); break;
            case 3: s.resize(pos); break;
          }
        }
        try {
          Mesh back = parse_mesh_string(s, f, "mutated");
          validate(back, "mutated");
        } catch (const surf2d::Error&) {
          // expected for most mutations
        } catch (const std::exception& e) {
          ADD_FAILURE() << "format " << int(f) << " iteration " << iter << ": non-surf2d exception " << e.what();
        }
      }
    }
}
