#pragma once
// CLI11 validators with messages in the user's terms, shared by `surf2d` and
// `surf2d-view` (header-only): `--levels abc` says "'abc' is not a whole
// number (expected 0 to 12)" rather than "not in range", and names are
// matched in any case (`--space LAB`), as the file formats accept them.
// Also the parse step both programs end the same way (parse_command_line).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <charconv>
#include <functional>
#include <string>
#include <vector>

namespace surf2d::app {

/// A whole number in [lo, hi] (leading/trailing blanks allowed).
inline CLI::Validator integer_range(long long lo, long long hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const size_t b = text.find_first_not_of(" \t"), e = text.find_last_not_of(" \t");
        long long v = 0;
        const char* first = b == std::string::npos ? text.data() : text.data() + b;
        const char* last = b == std::string::npos ? text.data() : text.data() + e + 1;
        if (first != last && *first == '+') ++first;
        const auto [end, ec] = std::from_chars(first, last, v);
        if (first == last || end != last || ec == std::errc::invalid_argument)
          return "'" + text + "' is not a whole number (expected " + range + ")";
        if (ec == std::errc::result_out_of_range || v < lo || v > hi)
          return "'" + text + "' is out of range (expected " + range + ")";
        text = std::to_string(v);
        return {};
      },
      "INT in " + range);
}

/// A finite number in [lo, hi] (leading/trailing blanks allowed); `unit`
/// (e.g. " degrees") follows the range in messages.
inline CLI::Validator number_range(double lo, double hi, std::string unit = "") {
  auto text_of = [](double d) {
    std::string s = std::to_string(d);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  const std::string range = text_of(lo) + " to " + text_of(hi) + unit;
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        size_t used = 0;
        double v = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "'" + text + "' is not a number (expected " + range + ")";
        }
        while (used < text.size() && (text[used] == ' ' || text[used] == '\t')) ++used;
        if (used != text.size() || !(v == v)) return "'" + text + "' is not a number (expected " + range + ")";
        if (!(v >= lo && v <= hi)) return "'" + text + "' is out of range (expected " + range + ")";
        return {};
      },
      "NUMBER in " + range);
}

/// A finite number > 0 (`what`: e.g. "a number of pixels").
inline CLI::Validator positive_number(std::string what = "a number") {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        size_t used = 0;
        double v = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        while (used > 0 && used < text.size() && (text[used] == ' ' || text[used] == '\t')) ++used;
        if (used == 0 || used != text.size() || !(v > 0) || v == HUGE_VAL)
          return "'" + text + "' is not " + what + " > 0";
        return {};
      },
      "NUMBER > 0");
}

/// One of `names` in any case; the value is replaced by the listed spelling.
inline CLI::Validator one_of(std::vector<std::string> names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return CLI::Validator(
      [names, list](std::string& text) -> std::string {
        auto lower = [](std::string s) {
          for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
          return s;
        };
        for (const auto& n : names)
          if (lower(n) == lower(text)) {
            text = n;
            return {};
          }
        return "'" + text + "' is not one of " + list;
      },
      "one of " + list);
}

/// Parses argv into `app`. Returns the code to exit with when the program
/// should end here: the --help / --version text printed (CLI11's code), or
/// a usage error, reported through `usage_error`, 2; otherwise -1.
inline int parse_command_line(CLI::App& app, int argc, char** argv,
                              const std::function<void(const CLI::ParseError&)>& usage_error) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    usage_error(e);
    return 2;
  }
  return -1;
}

}  // namespace surf2d::app
