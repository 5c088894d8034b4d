// The designed limits of the readers (issue #10): JSON nesting depth, numbers
// a double cannot hold, repeated keys, face size, element counts, valence and
// coordinate range. Each is refused with a ParseError / InputError naming the
// file, the element (line, column or JSON path) and the limit, never with a
// crash, a hang or a library's message; just inside each limit, input reads.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "core/json_read.h"
#include "halfedge/detail/text_scan.h"
#include "halfedge/io.h"
#include "halfedge/validate.h"

using namespace surf2d;

namespace {

/// The message of the InputError `f` throws; fails the test when it throws nothing.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

std::string nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

std::string mesh_with_comment(const std::string& comment) {
  return R"({"format": "surf2d-gradient-mesh", "version": 1, "comment": )" + comment +
         R"(, "vertices": [{"xy": [0, 0], "rgb": "#f00"}, {"xy": [1, 0], "rgb": "#0f0"}, {"xy": [0, 1], "rgb": "#00f"}],
            "faces": [[0, 1, 2]]})";
}

TEST(JsonLimits, DepthBeyondTheLimitIsRefusedQuicklyWithThePathAndTheLimit) {
  // The root object is level 1: 63 more arrays fit, 64 do not.
  EXPECT_NO_THROW(parse_json_text(mesh_with_comment(nested(63)), "ok.json"));
  for (int depth : {64, 65, 1000, 100000}) {
    SCOPED_TRACE(depth);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string m = input_error([&] { parse_json_text(mesh_with_comment(nested(depth)), "deep.json"); });
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
    EXPECT_NE(m.find("deep.json:1: column "), std::string::npos) << m;
    EXPECT_NE(m.find("$.comment[0][0]"), std::string::npos) << m;
    EXPECT_NE(m.find("nested deeper than 64 arrays/objects"), std::string::npos) << m;
    EXPECT_EQ(m.find("json.exception"), std::string::npos) << m;
  }
  // Through the mesh reader (was: a hang at 65 levels, a stack overflow at 10^5).
  const std::string m = input_error([] {
    parse_mesh_string(mesh_with_comment(nested(100000)), FileFormat::Json, "deep.gmesh.json");
  });
  EXPECT_NE(m.find("deep.gmesh.json:1: column 124: $.comment"), std::string::npos) << m;
}

TEST(JsonLimits, SyntaxErrorsAndHugeNumbersAreInTheUsersTerms) {
  std::string m = input_error([] { parse_json_text("{\"a\": [1, 2,\n 3 x]}", "f.json"); });
  EXPECT_EQ(m.find("json.exception"), std::string::npos) << m;
  EXPECT_NE(m.find("f.json:2: column 4: invalid JSON in an array"), std::string::npos) << m;
  m = input_error([] { parse_json_text("{\"a\": 1e999}", "f.json"); });
  EXPECT_NE(m.find("f.json:1: column 7: the number 1e999 is out of range"), std::string::npos) << m;
  m = input_error([] { parse_json_text("{\"a\": [1, 2", "f.json"); });
  EXPECT_NE(m.find("(is the file truncated?)"), std::string::npos) << m;
  m = input_error([] { parse_json_text("{\"a\": {\"b\": 1,\n \"b\": 2}}", "f.json"); });
  EXPECT_NE(m.find("f.json:2: column 7: $.a.b: duplicate key \"b\""), std::string::npos) << m;
  // The mesh reader's own errors give the line of the element.
  m = input_error([] {
    parse_mesh_string("{\"format\": \"surf2d-gradient-mesh\", \"version\": 1,\n \"vertices\": [\n {\"xy\": [0, \"a\"], "
                      "\"rgb\": \"#fff\"}],\n \"faces\": []}",
                      FileFormat::Json, "m.gmesh.json");
  });
  EXPECT_NE(m.find("m.gmesh.json:3: vertices[0].xy[1]: expected a number"), std::string::npos) << m;
}

TEST(JsonLimits, DomEstimateCoversTheParse) {
  // json_dom_bytes() is the memory guard's estimate: never below what the DOM
  // takes (here only checked to be sane: positive, growing with the text).
  const std::string small = "[" + std::string("0,") + "0]";
  std::string big = "[";
  for (int i = 0; i < 100000; ++i) big += "{\"xy\": [1, 2], \"rgb\": \"#fff\"},";
  big += "{}]";
  EXPECT_GT(json_dom_bytes(small), 0);
  EXPECT_GT(json_dom_bytes(big), 100000 * (64 + 2 * 96));  // an object and two keys per element at least
  EXPECT_LT(json_dom_bytes(big), 40.0 * big.size());
}

TEST(MeshLimits, FaceSizeIsLimitedInEveryFormat) {
  const long long n = detail::kMaxFaceSize + 1;
  std::string obj, off = "COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 0 1 0\n0 1 0 0 0 1\n" + std::to_string(n), json;
  obj = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf";
  json = R"({"format": "surf2d-gradient-mesh", "version": 1, "vertices": [{"xy": [0, 0], "rgb": "#f00"}], "faces": [[)";
  for (long long i = 0; i < n; ++i) {
    obj += " 1";
    off += " 0";
    json += i ? ",0" : "0";
  }
  json += "]]}";
  // Not a structured binding: clang 14 (the sanitizer build) cannot capture one in a lambda.
  for (const auto& input :
       {std::pair{obj, FileFormat::Obj}, std::pair{off + "\n", FileFormat::Off}, std::pair{json, FileFormat::Json}}) {
    const std::string m = input_error([&] { parse_mesh_string(input.first, input.second, "big"); });
    EXPECT_NE(m.find("face 0 has 1048577 vertices; surf2d reads faces of at most 1048576 (2^20) vertices"),
              std::string::npos)
        << m;
  }
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
                          "uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list int int "
                          "vertex_indices\nend_header\n0 0 1 2 3\n1 0 1 2 3\n0 1 1 2 3\n1048577 0 1 2\n";
  const std::string m = input_error([&] { parse_mesh_string(ply, FileFormat::Ply, "big.ply"); });
  EXPECT_NE(m.find("claims 1048577 entries; surf2d reads faces of at most 1048576 (2^20) vertices"), std::string::npos)
      << m;
}

TEST(MeshLimits, ElementCountsBeyondTheLimitAreRefusedFromTheHeader) {
  std::string m = input_error([] { parse_mesh_string("OFF\n1073741825 1 0\n", FileFormat::Off, "h.off"); });
  EXPECT_NE(m.find("h.off:2: vertex count 1073741825 exceeds surf2d's limit of 1073741824 (2^30)"), std::string::npos)
      << m;
  m = input_error([] {
    parse_mesh_string("ply\nformat binary_little_endian 1.0\nelement vertex 1073741825\nproperty float x\nproperty "
                      "float y\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 0\n"
                      "property list uchar int vertex_indices\nend_header\n",
                      FileFormat::Ply, "h.ply");
  });
  EXPECT_NE(m.find("element count exceeds surf2d's limit of 1073741824 (2^30)"), std::string::npos) << m;
  // A count the data cannot hold is refused before anything is allocated.
  m = input_error([] {
    parse_mesh_string("ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty "
                      "float y\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 0\n"
                      "property list uchar int vertex_indices\nend_header\n\x01\x02",
                      FileFormat::Ply, "t.ply");
  });
  EXPECT_NE(m.find("the header declares 1000000000 'vertex' elements but the data ends"), std::string::npos) << m;
}

TEST(MeshLimits, ValenceBeyondTheLimitIsRefusedNamingTheVertex) {
  // A fan of kMaxValence + 1 triangles around vertex 0.
  Mesh m;
  const int n = kMaxValence + 1;
  m.add_vertex({0, 0}, {1, 1, 1});
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    m.add_vertex({std::cos(a), std::sin(a)}, {0.5f, 0.5f, 0.5f});
  }
  m.face_vertices.reserve(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) m.add_face({0, 1 + i, 1 + (i + 1) % n});
  const std::string msg = input_error([&] { validate(m, "fan.obj"); });
  EXPECT_NE(msg.find("fan.obj: vertex 0 lies in more than 1048576 faces (2^20), surf2d's limit"), std::string::npos)
      << msg;
}

TEST(MeshLimits, CoordinatesBeyondTheRangeAreBadInputNamingTheVertex) {
  const std::string ok = "v -1e15 0 0 1 0 0\nv 1e15 0 0 0 1 0\nv 0 1e15 0 0 0 1\nf 1 2 3\n";
  Mesh mesh = parse_mesh_string(ok, FileFormat::Obj, "ok.obj");
  EXPECT_NO_THROW(validate(mesh, "ok.obj"));
  const std::string far = "v -1e308 -1e308 0 1 0 0\nv 1e308 -1e308 0 0 1 0\nv 1e308 1e308 0 0 0 1\nf 1 2 3\n";
  mesh = parse_mesh_string(far, FileFormat::Obj, "far.obj");
  const std::string m = input_error([&] { validate(mesh, "far.obj"); });
  EXPECT_NE(m.find("far.obj: vertex 0 lies at (-1e+308, -1e+308), beyond surf2d's coordinate range of +-1e15"),
            std::string::npos)
      << m;
}

TEST(Messages, QuotedTokensEndWhereTheySeemTo) {
  // The user's text in a message: quotes, backslashes and control bytes
  // escaped, so a token never closes the quote early or reaches the terminal raw.
  EXPECT_EQ(detail::quoted("it's"), "'it\\x27s'");
  EXPECT_EQ(detail::quoted("a\"b"), "'a\"b'");
  EXPECT_EQ(detail::quoted("a\\b\x01"), "'a\\x5cb\\x01'");
  try {
    parse_mesh_string("v 0 0 0\nv 1 0 0\nv 0 1 0\nx''y 1\nf 1 2 3\n", FileFormat::Obj, "q.obj");
    FAIL() << "accepted";
  } catch (const ParseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("q.obj:4:"), std::string::npos) << m;
    EXPECT_NE(m.find("'x\\x27\\x27y'"), std::string::npos) << m;
  }
}

}  // namespace
