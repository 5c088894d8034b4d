#include "core/memory_limit.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.h"

namespace surf2d {
namespace {
constexpr double kMiB = 1024.0 * 1024.0;
}  // namespace

double memory_limit() {
  if (const char* env = std::getenv("SURF2D_MEMORY_LIMIT"); env && *env) {
    const std::string text = env;
    char* end = nullptr;
    double v = std::strtod(text.c_str(), &end);
    std::string suffix(end ? end : "");
    while (!suffix.empty() && std::isspace(static_cast<unsigned char>(suffix.back()))) suffix.pop_back();
    const std::string units = "KMGT";
    if (suffix.size() == 1 || (suffix.size() == 2 && (suffix[1] == 'B' || suffix[1] == 'b')) ||
        (suffix.size() == 3 && suffix.substr(1) == "iB")) {
      const size_t u = units.find(static_cast<char>(std::toupper(static_cast<unsigned char>(suffix[0]))));
      if (u == std::string::npos) v = -1;
      else v *= std::pow(1024.0, static_cast<double>(u + 1));
    } else if (!suffix.empty()) {
      v = -1;
    }
    if (!(v > 0) || !std::isfinite(v))
      throw ArgumentError("SURF2D_MEMORY_LIMIT='" + text +
                          "': expected a size in bytes, optionally with K, M, G or T (powers of 1024), e.g. 4G");
    return v;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return 0.8 * static_cast<double>(pages) * static_cast<double>(page);
  return 8.0 * 1024 * kMiB;
}

std::string memory_limit_source() {
  return std::getenv("SURF2D_MEMORY_LIMIT") ? " (SURF2D_MEMORY_LIMIT)"
                                            : " (80 % of this machine's memory; SURF2D_MEMORY_LIMIT sets it)";
}

MemoryEstimate& MemoryEstimate::add(const std::string& what, double bytes) {
  if (bytes > 0) {
    bytes_ += bytes;
    parts_.emplace_back(what, bytes);
  }
  return *this;
}

std::string MemoryEstimate::breakdown() const {
  auto parts = parts_;
  std::stable_sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string s;
  for (const auto& part : parts) s += (s.empty() ? "" : "; ") + part.first + ": " + format_bytes(part.second);
  return s;
}

std::string format_bytes(double bytes) {
  char buf[64];
  if (bytes >= 1024 * kMiB) std::snprintf(buf, sizeof buf, "%.2f GiB", bytes / (1024 * kMiB));
  else std::snprintf(buf, sizeof buf, "%.1f MiB", bytes / kMiB);
  return buf;
}

}  // namespace surf2d
