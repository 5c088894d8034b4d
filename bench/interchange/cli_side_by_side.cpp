// The CLI comparison of surf2d_bench_interchange (cli_side_by_side.h).
#include "cli_side_by_side.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "halfedge/io.h"
#include "tests/meshes/meshes.h"

namespace surf2d::bench {
namespace {

namespace fs = std::filesystem;

struct ChildRun {
  double wall = 0, cpu = 0, peak_mib = 0;
  bool ok = false;
};

/// Runs argv (stdout / stderr to `log`), with its wall time, CPU time and peak RSS.
ChildRun run_child(const std::vector<std::string>& args, const std::string& log) {
  ChildRun r;
  std::fflush(stdout);
  std::fflush(stderr);
  const double t0 = now_seconds();
  const pid_t pid = fork();
  if (pid == 0) {
    if (std::freopen(log.c_str(), "w", stderr) == nullptr) _exit(127);
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(127);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  if (pid < 0 || wait4(pid, &status, 0, &ru) != pid) return r;
  r.wall = now_seconds() - t0;
  r.cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
          1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.peak_mib = static_cast<double>(ru.ru_maxrss) / 1024.0;
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return r;
}

/// The patch report ("surf2d: OUT: patch level ...") in a log.
std::string report_line(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return {};
  std::string line, found;
  for (int ch; (ch = std::fgetc(f)) != EOF;) {
    if (ch != '\n' && ch != '\r') {
      line += static_cast<char>(ch);
      continue;
    }
    if (line.find("patch level") != std::string::npos) found = line;
    line.clear();
  }
  std::fclose(f);
  const size_t at = found.find("patch level");
  return at == std::string::npos ? found : found.substr(at);
}

}  // namespace

int convert_side_by_side(const std::string& ours, const std::string& other, int runs) {
  const fs::path dir = fs::temp_directory_path() / ("surf2d_bench_interchange_" + std::to_string(getpid()));
  fs::create_directories(dir);
  struct Case {
    const char* name;
    Mesh mesh;
  };
  const Case cases[] = {{"jittered grid", test::jittered_grid(100, 100, 1000, 1000, 7)},
                        {"irregular mesh", test::irregular_mesh(100, 1000, 11)}};
  int code = 0;
  std::printf("surf2d convert MESH OUT.pdf, this build (%s) and the other (%s) alternating, %d runs each;"
              " load average %s\n",
              ours.c_str(), other.c_str(), runs, load_average().c_str());
  for (const Case& c : cases) {
    const fs::path mesh = dir / "mesh.gmesh.json";
    write_mesh(c.mesh, mesh);
    std::vector<double> wall[2], cpu[2], peak[2];
    long long bytes[2] = {0, 0};
    std::string report[2];
    for (int run = 0; run < runs; ++run)
      for (int k = 0; k < 2; ++k) {  // other first, then ours, each run
        const int who = (run % 2 == 0) ? k : 1 - k;  // (and the order alternates too)
        const fs::path out = dir / (who == 0 ? "other.pdf" : "ours.pdf");
        const std::string log = (dir / (who == 0 ? "other.log" : "ours.log")).string();
        const ChildRun r = run_child({who == 0 ? other : ours, "convert", mesh.string(), out.string()}, log);
        if (!r.ok) {
          std::printf("  %s: %s convert failed (see %s)\n", c.name, who == 0 ? "the other" : "our", log.c_str());
          code = 2;
          continue;
        }
        wall[who].push_back(r.wall);
        cpu[who].push_back(r.cpu);
        peak[who].push_back(r.peak_mib);
        bytes[who] = static_cast<long long>(fs::file_size(out));
        report[who] = report_line(log);
      }
    if (wall[0].empty() || wall[1].empty()) continue;
    std::printf("%s (%d faces):\n", c.name, c.mesh.num_faces());
    const double mb = 1e-6;
    for (int who : {0, 1}) {
      const double w = median_of(wall[who]), t = median_of(cpu[who]), s = bytes[who] * mb;
      std::printf("  %-5s %s\n", who == 0 ? "other" : "ours", report[who].c_str());
      std::printf("  %-5s wall %.3f s (min %.3f), CPU %.3f s, peak %.0f MiB, %.2f MB; target < 1 s wall %s,"
                  " < 20 MB %s\n",
                  who == 0 ? "other" : "ours", w, *std::min_element(wall[who].begin(), wall[who].end()), t,
                  median_of(peak[who]), s, w < 1.0 ? "PASS" : "MISS", s < 20.0 ? "PASS" : "MISS");
    }
    std::printf("  ours / other: wall %.3f, CPU %.3f, size %.3f, peak memory %.3f\n",
                median_of(wall[1]) / median_of(wall[0]), median_of(cpu[1]) / median_of(cpu[0]),
                static_cast<double>(bytes[1]) / static_cast<double>(bytes[0]),
                median_of(peak[1]) / median_of(peak[0]));
  }
  fs::remove_all(dir);
  return code;
}

}  // namespace surf2d::bench
