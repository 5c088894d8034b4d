#pragma once
// Edits in the native JSON format (docs/edits.md). In a *.gmesh.json file they
// are the top-level key "edits":
//   "edits": {"scheme": "ternary", "color_space": "lab", "vertices": [
//     {"level": 2, "vertex": 17, "move": [0.5, -0.25]},
//     {"level": 2, "vertex": 40, "color_offset": [4.5, 0, -2]},
//     {"level": 3, "vertex": 9, "pin": "#ff8000"} ]}
// "pin" is an sRGB colour ("#rrggbb" or [r, g, b] in [0,1]); "color_offset" is
// a delta in "color_space". Numbers are written shortest-round-trip, so edits
// survive save and load bit for bit. Records are sorted by (level, vertex).
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "edits/edits.h"

namespace surf2d {

/// Largest |dx|, |dy| of a move edit (beyond it doubles have no sub-unit
/// precision and the stencils can overflow): larger values are bad input.
inline constexpr double kMaxEditMove = 1e15;
/// Largest |component| of a colour offset (any working space; Lab spans ~100):
/// larger values are bad input (they would overflow the colour conversions).
inline constexpr double kMaxEditColorOffset = 1e6;

/// Edits -> the JSON object above.
nlohmann::json edits_to_json(const Edits& edits);

/// The JSON object above -> Edits. Throws ParseError naming `file` and the
/// element ("edits.vertices[3].level: ...") for unknown keys, wrong types,
/// negative or non-integer levels/indices, non-finite numbers, colours outside
/// [0,1], |move| > kMaxEditMove, |colour offset| > kMaxEditColorOffset, an
/// edit with both "color_offset" and "pin", and duplicate targets. `text`,
/// when given, is the whole file the object was parsed from (its top-level
/// key "edits"): messages then give the line.
Edits edits_from_json(const nlohmann::json& j, const std::string& file = "edits", std::string_view text = {});

/// The text written into files: like edits_to_json(...).dump() but one record
/// per line, indented for a top-level key.
std::string format_edits_json(const Edits& edits);

}  // namespace surf2d
