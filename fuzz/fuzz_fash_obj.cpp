// The FASH tool's OBJ dialect (interchange/fash_obj.cpp): any bytes as such a
// file. A mesh that comes out validates, has finite positions and colours in
// [0, 1], and its edits are finite; messages and per-line warnings name the
// input.
#include <cmath>

#include "fuzz/harness.h"
#include "halfedge/validate.h"
#include "interchange/fash_obj.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  (void)is_fash_obj(data);  // must never throw
  MeshWithEdits file;
  Warnings warnings;
  if (!fuzz::expect_input_errors([&] { file = parse_fash_obj(data, fuzz::kInputName, &warnings); })) return;
  for (const std::string& w : warnings) fuzz::check_message(w, fuzz::kInputName);
  for (const Vec2& p : file.mesh.positions) fuzz::expect(std::isfinite(p.x) && std::isfinite(p.y), "non-finite vertex");
  for (const Color3& c : file.mesh.colors)
    for (int k = 0; k < 3; ++k) fuzz::expect(c[k] >= 0 && c[k] <= 1, "a colour outside [0, 1]");
  for (const auto& [key, e] : file.edits.vertices) {
    fuzz::expect(std::isfinite(e.move.x) && std::isfinite(e.move.y), "a non-finite position edit");
    for (int k = 0; k < 3; ++k)
      fuzz::expect(std::isfinite(e.color_offset[k]) && e.pin[k] >= 0 && e.pin[k] <= 1, "a bad colour edit");
  }
  try {
    validate(file.mesh, "parsed");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("a parsed mesh does not validate: ") + e.what());
  }
}
