#include "svg/length.h"

#include "svg/detail/scan.h"

namespace surf2d::svg {

double Length::to_user(double percent_of) const {
  switch (unit) {
    case Unit::None:
    case Unit::Px: return value;
    case Unit::In: return value * 96;
    case Unit::Cm: return value * 96 / 2.54;
    case Unit::Mm: return value * 96 / 25.4;
    case Unit::Q: return value * 96 / 101.6;
    case Unit::Pt: return value * 96 / 72;
    case Unit::Pc: return value * 16;
    case Unit::Em: return value * 16;
    case Unit::Ex: return value * 8;
    case Unit::Percent: return value / 100 * percent_of;
  }
  return value;
}

std::optional<Length> parse_length(std::string_view text) {
  detail::Scanner sc{detail::trim(text)};
  std::optional<double> v;
  try {
    v = sc.number();
  } catch (const SyntaxError&) {
    return std::nullopt;
  }
  if (!v) return std::nullopt;
  const std::string unit = detail::lower(sc.s.substr(sc.i));
  Length l;
  l.value = *v;
  using U = Length::Unit;
  if (unit.empty()) l.unit = U::None;
  else if (unit == "px") l.unit = U::Px;
  else if (unit == "in") l.unit = U::In;
  else if (unit == "cm") l.unit = U::Cm;
  else if (unit == "mm") l.unit = U::Mm;
  else if (unit == "q") l.unit = U::Q;
  else if (unit == "pt") l.unit = U::Pt;
  else if (unit == "pc") l.unit = U::Pc;
  else if (unit == "em") l.unit = U::Em;
  else if (unit == "ex") l.unit = U::Ex;
  else if (unit == "%") l.unit = U::Percent;
  else return std::nullopt;
  return l;
}

std::string unit_name(Length::Unit u) {
  switch (u) {
    case Length::Unit::None: return "";
    case Length::Unit::Px: return "px";
    case Length::Unit::In: return "in";
    case Length::Unit::Cm: return "cm";
    case Length::Unit::Mm: return "mm";
    case Length::Unit::Q: return "Q";
    case Length::Unit::Pt: return "pt";
    case Length::Unit::Pc: return "pc";
    case Length::Unit::Em: return "em";
    case Length::Unit::Ex: return "ex";
    case Length::Unit::Percent: return "%";
  }
  return "";
}

}  // namespace surf2d::svg
