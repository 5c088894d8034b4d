// The "edits" object of a native mesh file (edits/edits_json.cpp): any bytes
// parsed as JSON (the same parser and limits as every reader), then read as
// edits. Edits that read must survive format_edits_json() bit for bit.
#include "edits/edits_json.h"
#include "fuzz/harness.h"
#include "core/json_read.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  nlohmann::json j;
  if (!fuzz::expect_input_errors([&] { j = parse_json_text(data, fuzz::kInputName); })) return;
  Edits edits;
  if (!fuzz::expect_input_errors([&] { edits = edits_from_json(j, fuzz::kInputName); })) return;
  Edits back;
  try {
    back = edits_from_json(parse_json_text(format_edits_json(edits), "round-trip"), "round-trip");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("edits that read do not read back after writing: ") + e.what());
  }
  fuzz::expect(edits == back, "the edits changed in a write/read round trip");
}
