// Process measurements of the benchmark harness (harness.h).
#include "bench/harness.h"

#include <cstdio>

#include <sys/resource.h>

namespace surf2d::bench {

void reset_peak_rss() {
  // Writing 5 to clear_refs resets VmHWM (Linux >= 4.0); harmless elsewhere.
  if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", f);
    std::fclose(f);
  }
}

double peak_rss_mib() {
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    long kib = -1;
    while (std::fgets(line, sizeof line, f))
      if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
    std::fclose(f);
    if (kib >= 0) return static_cast<double>(kib) / 1024.0;
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

std::string load_average() {
  std::string s = "?";
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    char buf[128] = {};
    if (std::fgets(buf, sizeof buf, f)) s = std::string(buf, buf + std::string(buf).find_last_not_of("\n") + 1);
    std::fclose(f);
  }
  return s;
}

}  // namespace surf2d::bench
