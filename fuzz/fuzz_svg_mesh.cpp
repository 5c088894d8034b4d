// The SVG 2 mesh-gradient importer (interchange/svg_import.cpp) on the SVG
// reader: any bytes as an SVG file. What it imports must be a valid mesh with
// finite positions, colours in [0, 1] and finite edits, every message naming
// the input.
#include <cmath>

#include "fuzz/harness.h"
#include "halfedge/validate.h"
#include "interchange/svg_import.h"
#include "svg/document.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  SvgMeshImport imp;
  if (!fuzz::expect_input_errors([&] { imp = import_svg_meshes(svg::parse_svg(data, fuzz::kInputName)); })) return;
  for (const std::string& w : imp.warnings) fuzz::check_message(w, fuzz::kInputName);
  fuzz::expect(!imp.meshes.empty(), "an import without meshes returned normally");
  for (const ImportedMesh& m : imp.meshes) {
    fuzz::expect(m.mesh.num_faces() > 0, "an imported mesh without faces: " + m.gradient);
    for (const Vec2& p : m.mesh.positions)
      fuzz::expect(std::isfinite(p.x) && std::isfinite(p.y), "a non-finite vertex in " + m.gradient);
    for (const Color3& c : m.mesh.colors)
      for (int k = 0; k < 3; ++k) fuzz::expect(c[k] >= 0 && c[k] <= 1, "a colour outside [0, 1] in " + m.gradient);
    for (const auto& [key, e] : m.edits.vertices)
      fuzz::expect(std::isfinite(e.move.x) && std::isfinite(e.move.y), "a non-finite edit in " + m.gradient);
    fuzz::expect(std::isfinite(m.side_error) && m.side_error >= 0, "side_error is not a distance");
    try {
      Mesh copy = m.mesh;  // validate() takes a mutable mesh
      validate(copy, "imported");
    } catch (const std::exception& e) {
      fuzz::finding(std::string("an imported mesh does not validate: ") + e.what());
    }
  }
}
