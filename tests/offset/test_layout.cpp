// Offset meshes do not depend on the heap layout: the same drawing gives the
// same meshes, bit for bit, whatever was allocated before (the Voronoi
// diagram used to be numbered and oriented in the address order of CGAL's
// faces, so Solution 1's meshes changed with the environment's size: the
// OffsetScale tests failed or passed depending on the working directory).
// Both solutions, exact and raster, serial and on two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "offset/offset.h"
#include "random_drawings.h"
#include "tests/support/heap_noise.h"

using namespace surf2d;
using namespace surf2d::offset;
using namespace surf2d::offset::testing;

using surf2d::test::HeapNoise;

namespace {

// The meshes (names, faces, positions and heights in hex) and the warnings.
std::string describe(const OffsetResult& r) {
  std::string out;
  char buf[96];
  for (const ControlMesh& m : r.meshes) {
    out += m.name + "\n";
    for (int f : m.mesh.face_offsets) out += std::to_string(f) + " ";
    out += "\n";
    for (int v : m.mesh.face_vertices) out += std::to_string(v) + " ";
    out += "\n";
    for (std::size_t v = 0; v < m.mesh.positions.size(); ++v) {
      std::snprintf(buf, sizeof buf, "%a %a %a\n", m.mesh.positions[v].x, m.mesh.positions[v].y, m.heights[v]);
      out += buf;
    }
  }
  for (const std::string& w : r.warnings) out += w + "\n";
  return out;
}

}  // namespace

TEST(OffsetLayout, MeshesDoNotDependOnEarlierAllocations) {
  for (const Solution solution : {Solution::Rays, Solution::Particles})
    for (const bool raster : {false, true})
      for (unsigned seed = 1030; seed < 1036; ++seed) {
        Gen g(seed);
        Drawing d = g.drawing();
        for (auto& cv : d.curves)
          for (int s = 0; s < 2; ++s)
            for (auto& a : cv.attributes[s]) a.extent = g.u(0, 1) < 0.2 ? INFINITY : g.u(0, 60);
        OffsetOptions o;
        o.solution = solution;
        o.raster = raster;
        o.pixel = 0.5;
        const std::string what = std::string(solution == Solution::Rays ? "Solution 1" : "Solution 2") +
                                 (raster ? " raster" : " exact") + ", seed " + std::to_string(seed);
        o.threads = 1;
        const std::string first = describe(make_control_meshes(d, o));
        ASSERT_FALSE(first.empty()) << what;
        for (unsigned trial = 1; trial <= 3; ++trial) {
          const HeapNoise noise(seed * 7 + trial, 400 * int(trial));
          o.threads = trial == 3 ? 2 : 1;
          EXPECT_EQ(describe(make_control_meshes(d, o)), first) << what << ", trial " << trial << ", threads " << o.threads;
        }
      }
}
