// Per-level golden meshes (as OpenSubdiv keeps per-level baselines): every
// level 1..3 of a few examples under each scheme, compared with the files in
// tests/subdivide/golden/ — the topology exactly, positions and working-space
// colours to a tolerance of a few units in the last place (the evaluation is
// deterministic; the tolerance only admits a reordering of floating-point
// sums, which would be a deliberate change). Regenerate after an intended
// change with SURF2D_UPDATE_GOLDEN=1 (see golden/README.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "halfedge/io.h"
#include "subdivide/refine.h"

using namespace surf2d;

namespace {

const std::filesystem::path kSource = SURF2D_SOURCE_DIR;

struct Case {
  const char* mesh;
  Scheme scheme;
  int level;
};

std::string golden_name(const Case& c) {
  return std::string(c.mesh) + "." + to_string(c.scheme) + ".l" + std::to_string(c.level) + ".txt";
}

std::string format(const RefinedMesh& m, const Case& c) {
  std::ostringstream os;
  os << "surf2d golden level mesh 1\n"
     << "mesh " << c.mesh << " scheme " << to_string(c.scheme) << " level " << c.level << " space "
     << to_string(m.space) << " vertices " << m.num_vertices() << " faces " << m.num_faces() << "\n";
  char buf[256];
  for (int v = 0; v < m.num_vertices(); ++v) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g %.17g %.17g\n", m.positions[v].x, m.positions[v].y,
                  m.colors[v][0], m.colors[v][1], m.colors[v][2]);
    os << buf;
  }
  for (int f = 0; f < m.num_faces(); ++f) {
    os << "f";
    for (int k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) os << ' ' << m.face_vertices[k];
    os << '\n';
  }
  return os.str();
}

RefinedMesh parse(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  RefinedMesh m;
  std::getline(in, line);
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      Vec2 p;
      std::array<double, 3> c;
      ls >> p.x >> p.y >> c[0] >> c[1] >> c[2];
      m.positions.push_back(p);
      m.colors.push_back(c);
    } else if (tag == "f") {
      int i;
      while (ls >> i) m.face_vertices.push_back(i);
      m.face_offsets.push_back(static_cast<int>(m.face_vertices.size()));
    }
  }
  return m;
}

class GoldenLevels : public ::testing::TestWithParam<Case> {};

TEST_P(GoldenLevels, MatchesTheBaseline) {
  const Case c = GetParam();
  const Mesh control = read_mesh(kSource / "examples" / (std::string(c.mesh) + ".gmesh.json"));
  RefineOptions o;
  o.scheme = c.scheme;
  o.levels = c.level;
  const RefinedMesh m = refine(control, o);
  const std::filesystem::path file = kSource / "tests" / "subdivide" / "golden" / golden_name(c);
  if (std::getenv("SURF2D_UPDATE_GOLDEN")) {
    std::ofstream(file, std::ios::binary) << format(m, c);
    GTEST_SKIP() << "wrote " << file;
  }
  std::ifstream in(file, std::ios::binary);
  ASSERT_TRUE(in) << file << " is missing; run with SURF2D_UPDATE_GOLDEN=1 to create it";
  std::stringstream text;
  text << in.rdbuf();
  const RefinedMesh g = parse(text.str());
  ASSERT_EQ(m.num_vertices(), g.num_vertices());
  ASSERT_EQ(m.face_offsets, g.face_offsets);
  ASSERT_EQ(m.face_vertices, g.face_vertices);
  // Tolerances: 8 ulp of the largest coordinate / colour magnitude.
  double pmax = 0, cmax = 0;
  for (int v = 0; v < g.num_vertices(); ++v) {
    pmax = std::max({pmax, std::fabs(g.positions[v].x), std::fabs(g.positions[v].y)});
    for (double x : g.colors[v]) cmax = std::max(cmax, std::fabs(x));
  }
  const double ptol = 8 * pmax * 0x1p-52, ctol = 8 * cmax * 0x1p-52;
  int exact = 0;
  for (int v = 0; v < g.num_vertices(); ++v) {
    ASSERT_NEAR(m.positions[v].x, g.positions[v].x, ptol) << "vertex " << v;
    ASSERT_NEAR(m.positions[v].y, g.positions[v].y, ptol) << "vertex " << v;
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(m.colors[v][k], g.colors[v][k], ctol) << "vertex " << v;
    exact += m.positions[v] == g.positions[v] && m.colors[v] == g.colors[v];
  }
  // Today the evaluation reproduces the baseline bit for bit.
  EXPECT_EQ(exact, g.num_vertices());
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const char* mesh : {"star", "lshape", "creases"})
    for (Scheme s : {Scheme::Ternary, Scheme::Binary, Scheme::CatmullClark})
      for (int level = 1; level <= (std::string(mesh) == "creases" ? 2 : 3); ++level) out.push_back({mesh, s, level});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Examples, GoldenLevels, ::testing::ValuesIn(cases()), [](const auto& info) {
  std::string n = golden_name(info.param);
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

}  // namespace
