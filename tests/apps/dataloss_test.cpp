// Saving never loses the previous version: `surf2d` is killed with SIGKILL at
// random moments while it writes a large output over an existing file. The
// file is then either the old version, intact, or the complete new one; a
// temporary file the killed run left is never taken for an output and is
// removed by the next run that writes there.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/inotify.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "tests/apps/run.h"

extern char** environ;

namespace surf2d::test {
namespace {

/// An n x n grid of unit quads with varied colours, as a native file.
void write_grid(const fs::path& p, int n) {
  std::ofstream out(p, std::ios::binary);
  out << "{\"format\": \"surf2d-gradient-mesh\", \"version\": 1, \"vertices\": [";
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      char rgb[8];
      std::snprintf(rgb, sizeof rgb, "#%02x%02x%02x", (x * 37) % 256, (y * 53) % 256, ((x + y) * 11) % 256);
      out << (x || y ? ",\n" : "\n") << "{\"xy\": [" << x << ", " << y << "], \"rgb\": \"" << rgb << "\"}";
    }
  out << "],\n\"faces\": [";
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int a = y * (n + 1) + x;
      out << (x || y ? ",\n" : "\n") << "[" << a << ", " << a + 1 << ", " << a + n + 2 << ", " << a + n + 1 << "]";
    }
  out << "]}\n";
}

/// Starts `surf2d args...` with its output discarded; returns the pid.
pid_t spawn_surf2d(const std::vector<std::string>& args) {
  std::vector<std::string> all = {SURF2D_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, SURF2D_EXE, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0) << "posix_spawn failed";
  return pid;
}

/// Files of `dir` whose names mark them as surf2d's temporaries.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp") != std::string::npos || n.find("surf2d-tmp") != std::string::npos) out.push_back(n);
  }
  return out;
}

/// Watches `dir` (inotify) for the creation of a temporary file and for
/// the rename that completes the output.
class WriteWatch {
 public:
  explicit WriteWatch(const fs::path& dir) : fd_(::inotify_init1(IN_CLOEXEC | IN_NONBLOCK)) {
    EXPECT_GE(fd_, 0) << "inotify_init1 failed";
    if (fd_ >= 0) EXPECT_GE(::inotify_add_watch(fd_, dir.c_str(), IN_CREATE | IN_MOVED_TO), 0);
  }
  ~WriteWatch() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// Waits up to `seconds` for an event whose file name contains `part`;
  /// true if one came.
  bool wait_for(uint32_t mask, const std::string& part, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    alignas(inotify_event) char buf[4096];
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (::poll(&p, 1, static_cast<int>(std::max<long long>(1, left.count()))) <= 0) continue;
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      for (ssize_t off = 0; off < n;) {
        const auto* ev = reinterpret_cast<const inotify_event*>(buf + off);
        if ((ev->mask & mask) && ev->len > 0 && std::string(ev->name).find(part) != std::string::npos) return true;
        off += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
      }
    }
    return false;
  }

 private:
  int fd_;
};

struct KillStats {
  int old_kept = 0, new_complete = 0, mid_write = 0;
};

/// Runs `args` (which writes `out`) `trials` times over a copy of
/// `old_bytes` and kills it with SIGKILL: most kills at a random moment of
/// the write itself (after its temporary file appears, within the measured
/// `write_seconds` from there to the rename), the others anywhere in the
/// run. Every outcome must be the old file or `new_bytes`, never anything
/// else.
KillStats kill_while_writing(const std::vector<std::string>& args, const fs::path& out, const std::string& old_bytes,
                             const std::string& new_bytes, double run_seconds, double write_seconds, int trials) {
  KillStats stats;
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> during_write(0.0, 1.2), anywhere(0.0, 1.05);
  for (int t = 0; t < trials; ++t) {
    {
      std::ofstream o(out, std::ios::binary | std::ios::trunc);
      o << old_bytes;
    }
    WriteWatch watch(out.parent_path());
    const pid_t pid = spawn_surf2d(args);
    double at;
    if (t % 4 == 3) {
      at = anywhere(rng) * run_seconds;
      std::this_thread::sleep_for(std::chrono::duration<double>(at));
    } else {
      at = during_write(rng) * write_seconds;
      EXPECT_TRUE(watch.wait_for(IN_CREATE, "surf2d-tmp", 10 * run_seconds + 10)) << "trial " << t << ": no temporary file";
      std::this_thread::sleep_for(std::chrono::duration<double>(at));
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const std::string now = slurp(out);
    if (now == old_bytes) ++stats.old_kept;
    else if (now == new_bytes) ++stats.new_complete;
    else ADD_FAILURE() << "trial " << t << " (kill " << at << " s " << (t % 4 == 3 ? "into the run" : "into the write")
                       << "): " << out << " is neither the old file nor the complete new one (" << now.size()
                       << " bytes; old " << old_bytes.size() << ", new " << new_bytes.size() << ")";
    // A temporary of this run (its name carries the pid) left behind: the
    // kill landed between its creation and the rename.
    for (const std::string& n : temporaries(out.parent_path()))
      if (n.find("-" + std::to_string(pid) + "-") != std::string::npos) {
        ++stats.mid_write;
        break;
      }
  }
  return stats;
}

/// Runs `args` to the end; returns its seconds and, through `write_seconds`,
/// the time from its temporary file's creation to the rename onto `out`.
double seconds_of(const std::vector<std::string>& args, const fs::path& out, double* write_seconds = nullptr) {
  WriteWatch watch(out.parent_path());
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = spawn_surf2d(args);
  if (write_seconds) {
    EXPECT_TRUE(watch.wait_for(IN_CREATE, "surf2d-tmp", 600)) << "no temporary file";
    const auto c = std::chrono::steady_clock::now();
    EXPECT_TRUE(watch.wait_for(IN_MOVED_TO, out.filename().string(), 600)) << "no rename onto " << out;
    *write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - c).count();
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the uninterrupted run failed";
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A mesh small enough to evaluate quickly, written large (an OBJ of
/// several MB, a PNG of about 0.7 MB), killed 12 times, 9 of them during the write.
void check_kills_keep_old_file(const std::string& command, const std::string& output_name) {
  ScratchDir dir;
  const fs::path input = dir / "grid.gmesh.json";
  write_grid(input, 30);
  const fs::path reference = dir / ("reference" + output_name), out = dir / ("out" + output_name);
  std::vector<std::string> ref_args = {command, input.string(), "-o", reference.string(), "--levels", "2"};
  if (command == "render") ref_args = {command, input.string(), "-o", reference.string(), "--levels", "1", "-W", "1500"};
  double write_seconds = 0;
  const double seconds = seconds_of(ref_args, reference, &write_seconds);
  const std::string new_bytes = slurp(reference);
  ASSERT_GT(new_bytes.size(), 500000u) << "the output must be large enough to take a while to write";
  const std::string old_bytes = "the previous version, which must survive\n";
  std::vector<std::string> args = ref_args;
  args[3] = out.string();
  KillStats s = kill_while_writing(args, out, old_bytes, new_bytes, seconds, write_seconds, 12);
  // Under load the write window can be missed by every kill (the notice of
  // the temporary comes late): more rounds then, each asserting the same.
  for (int round = 0; round < 2 && (s.mid_write == 0 || s.old_kept == 0); ++round) {
    const KillStats more = kill_while_writing(args, out, old_bytes, new_bytes, seconds, write_seconds, 12);
    s.old_kept += more.old_kept, s.mid_write += more.mid_write, s.new_complete += more.new_complete;
  }
  std::printf("%s: run %.3f s, write %.4f s; of %d kills %d kept the old file (%d mid-write), %d left the new one\n",
              command.c_str(), seconds, write_seconds, s.old_kept + s.new_complete, s.old_kept, s.mid_write,
              s.new_complete);
  EXPECT_GT(s.old_kept, 0) << "no kill landed before the rename: the test measures nothing";
  EXPECT_GT(s.mid_write, 0) << "no kill landed between the temporary's creation and the rename (write took "
                            << write_seconds << " s)";
  // Temporaries left by the killed runs are hidden and never end in the
  // output's extension, so no glob of outputs (*.obj, *.png) takes them.
  for (const std::string& t : temporaries(dir.path())) {
    EXPECT_EQ(t[0], '.') << t;
    EXPECT_NE(t.substr(t.size() - output_name.size()), output_name) << t;
  }
  // The next run that writes there completes and leaves no temporary behind.
  EXPECT_GT(seconds_of(args, out), 0);
  EXPECT_EQ(slurp(out), new_bytes);
  EXPECT_TRUE(temporaries(dir.path()).empty()) << "left: " << temporaries(dir.path()).front();
}

TEST(DataLoss, SavingThroughLinksKeepsTheLinks) {
  ScratchDir dir;
  fs::create_directories(dir / "store");
  const fs::path target = dir / "store" / "mesh.gmesh.json", symlink = dir / "mesh.gmesh.json",
                 hard = dir / "copy.gmesh.json";
  ASSERT_EQ(run_surf2d("convert " + quote(example("grid")) + " " + quote(target), dir).code, 0);
  fs::create_symlink("store/mesh.gmesh.json", symlink);
  fs::create_hard_link(target, hard);
  // edit through the symbolic link, in place
  RunResult r = run_surf2d("edit " + quote(symlink) + " -o " + quote(symlink) + " --level 1 --vertex 3 --move 1,1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(symlink)) << "the link was replaced by a regular file";
  EXPECT_NE(slurp(target).find("\"edits\""), std::string::npos) << "the target holds the edit";
  EXPECT_EQ(slurp(hard), slurp(target)) << "the hard link was detached";
  // save through the hard link
  r = run_surf2d("edit " + quote(hard) + " -o " + quote(hard) + " --level 1 --vertex 4 --move 1,1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(hard), slurp(target));
  EXPECT_EQ(fs::hard_link_count(target), 2u);
  EXPECT_TRUE(temporaries(dir.path()).empty() && temporaries(dir / "store").empty());
}

TEST(DataLoss, AnInterruptedInPlaceSaveIsReportedWithTheBackup) {
  // What a run killed while rewriting a hard-linked file leaves: a truncated
  // file and, beside it, the backup of its previous version.
  ScratchDir dir;
  const fs::path file = dir / "m.gmesh.json";
  const std::string whole = slurp(example("grid"));
  {
    std::ofstream(file, std::ios::binary) << whole.substr(0, whole.size() / 2);
  }
  fs::create_hard_link(file, dir / "other.gmesh.json");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const fs::path backup = dir / (".m.gmesh.json.surf2d-backup-" + std::to_string(child) + "-9999-abc-0");
  {
    std::ofstream(backup, std::ios::binary) << whole;
  }
  RunResult r = run_surf2d("check " + quote(file), dir);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(file.string() + ": its last save was cut short"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("its previous version is in " + backup.string()), std::string::npos) << r.err;
  // The next save replaces it and removes the backup.
  r = run_surf2d("convert " + quote(example("grid")) + " " + quote(file), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(backup));
  EXPECT_EQ(run_surf2d("check " + quote(file), dir).code, 0);
}

TEST(DataLoss, SigkillWhileRefineWritesKeepsTheOldFile) { check_kills_keep_old_file("refine", ".obj"); }

TEST(DataLoss, SigkillWhileRenderWritesKeepsTheOldFile) { check_kills_keep_old_file("render", ".png"); }

}  // namespace
}  // namespace surf2d::test
