// Names of the face-varying interpolation modes (halfedge/mesh.h).
#include "core/enum_names.h"
#include "halfedge/mesh.h"

namespace surf2d {
namespace {

constexpr EnumName<FVarInterpolation> kNames[] = {
    {FVarInterpolation::None, "none"},
    {FVarInterpolation::CornersOnly, "corners_only"},
    {FVarInterpolation::CornersPlus1, "corners_plus1"},
    {FVarInterpolation::CornersPlus2, "corners_plus2"},
    {FVarInterpolation::Boundaries, "boundaries"},
    {FVarInterpolation::All, "all"},
};

}  // namespace

std::string_view to_string(FVarInterpolation m) { return enum_name(kNames, m); }

std::optional<FVarInterpolation> parse_fvar_interpolation(std::string_view s) {
  return parse_enum_name(kNames, s, /*ignore_case=*/false);
}

std::string fvar_interpolation_names() {
  std::string s;
  for (const auto& e : kNames) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

}  // namespace surf2d
