// The Lieng et al. 2017 OFF dialect (interchange/lieng_off.cpp): any bytes
// as such a file. A mesh that comes out validates, has finite positions,
// colours in [0, 1] and weights in [0, 2]; messages name the input.
#include <cmath>

#include "fuzz/harness.h"
#include "halfedge/validate.h"
#include "interchange/lieng_off.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  // The detector must never throw, whatever the bytes.
  const bool looks = is_lieng_off(data);
  MeshWithEdits file;
  Warnings warnings;
  if (!fuzz::expect_input_errors([&] { file = parse_lieng_off(data, fuzz::kInputName, &warnings); })) return;
  fuzz::expect(looks, "parse_lieng_off accepted a file is_lieng_off() does not recognise");
  for (const std::string& w : warnings) fuzz::check_message(w, fuzz::kInputName);
  for (const Vec2& p : file.mesh.positions) fuzz::expect(std::isfinite(p.x) && std::isfinite(p.y), "non-finite vertex");
  for (const Color3& c : file.mesh.colors)
    for (int k = 0; k < 3; ++k) fuzz::expect(c[k] >= 0 && c[k] <= 1, "a colour outside [0, 1]");
  for (const auto& [key, d] : file.mesh.weights) fuzz::expect(d >= 0 && d <= 2, "a weight outside [0, 2]");
  for (const auto& [key, e] : file.edits.vertices)
    fuzz::expect(std::isfinite(e.move.x) && std::isfinite(e.move.y), "a non-finite edit");
  try {
    validate(file.mesh, "parsed");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("a parsed mesh does not validate: ") + e.what());
  }
}
