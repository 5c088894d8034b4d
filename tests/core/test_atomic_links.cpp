// Atomic writes through links and after killed runs (issue #10): a symbolic
// link stays a link and its target is replaced; a hard link stays attached
// (the file is rewritten in place, its previous content kept in a backup
// until the new one is durable); temporaries and backups of processes that
// are gone are removed by the next write, those of live processes are not.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "tests/core/scratch.h"

using namespace surf2d;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return test::temp_dir("surf2d_links_"); }
using test::slurp;

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

int entries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

/// The pid of a process that has exited (and been reaped).
long dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(AtomicLinks, ASymbolicLinkStaysALinkAndItsTargetIsReplaced) {
  const fs::path dir = temp_dir();
  fs::create_directories(dir / "data");
  write_text(dir / "data" / "mesh.obj", "old\n");
  fs::create_symlink("data/mesh.obj", dir / "link.obj");       // relative
  fs::create_symlink(dir / "link.obj", dir / "link2.obj");     // a chain, absolute
  write_bytes_atomic(dir / "link2.obj", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir / "link.obj"));
  EXPECT_TRUE(fs::is_symlink(dir / "link2.obj"));
  EXPECT_EQ(slurp(dir / "data" / "mesh.obj"), "new\n");
  EXPECT_EQ(entries(dir / "data"), 1) << "no temporary left beside the target";
  EXPECT_EQ(entries(dir), 3);
  fs::remove_all(dir);
}

TEST(AtomicLinks, ADanglingLinkCreatesItsTargetAndALoopIsAnError) {
  const fs::path dir = temp_dir();
  fs::create_symlink("target.txt", dir / "dangling.txt");
  write_bytes_atomic(dir / "dangling.txt", "made\n");
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.txt"));
  EXPECT_EQ(slurp(dir / "target.txt"), "made\n");
  fs::create_symlink("b.txt", dir / "a.txt");
  fs::create_symlink("a.txt", dir / "b.txt");
  try {
    write_bytes_atomic(dir / "a.txt", "x");
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("too many levels of symbolic links"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(AtomicLinks, AHardLinkStaysAttached) {
  const fs::path dir = temp_dir();
  write_text(dir / "a.gmesh.json", "old content\n");
  fs::create_hard_link(dir / "a.gmesh.json", dir / "b.gmesh.json");
  ASSERT_EQ(::chmod((dir / "a.gmesh.json").c_str(), 0640), 0);
  struct stat before{}, a{}, b{};
  ASSERT_EQ(::stat((dir / "a.gmesh.json").c_str(), &before), 0);
  write_bytes_atomic(dir / "b.gmesh.json", "the new, longer content\n");
  ASSERT_EQ(::stat((dir / "a.gmesh.json").c_str(), &a), 0);
  ASSERT_EQ(::stat((dir / "b.gmesh.json").c_str(), &b), 0);
  EXPECT_EQ(a.st_ino, before.st_ino) << "the same file";
  EXPECT_EQ(b.st_ino, a.st_ino);
  EXPECT_EQ(a.st_nlink, 2u);
  EXPECT_EQ(a.st_mode & 0777, 0640u);
  EXPECT_EQ(slurp(dir / "a.gmesh.json"), "the new, longer content\n");
  write_bytes_atomic(dir / "a.gmesh.json", "short\n");  // and shorter again (truncated)
  EXPECT_EQ(slurp(dir / "b.gmesh.json"), "short\n");
  EXPECT_EQ(entries(dir), 2) << "the backup is gone once the write is durable";
  EXPECT_FALSE(interrupted_in_place_write(dir / "a.gmesh.json"));
  fs::remove_all(dir);
}

TEST(AtomicLinks, AnInterruptedInPlaceWriteIsFoundUntilTheNextWrite) {
  const fs::path dir = temp_dir();
  const fs::path file = dir / "m.obj";
  write_text(file, "partial ne");  // what a killed in-place rewrite may leave
  fs::create_hard_link(file, dir / "other.obj");
  const long pid = dead_pid();
  // The backup names the complete new content: 24 bytes with some hash.
  const fs::path backup = dir / (".m.obj.surf2d-backup-" + std::to_string(pid) + "-24-1234abcd-0");
  write_text(backup, "the previous version\n");
  const auto found = interrupted_in_place_write(file);
  ASSERT_TRUE(found);
  EXPECT_EQ(*found, backup);
  // A backup of a live process (this one) is another write in progress.
  const fs::path live = dir / (".m.obj.surf2d-backup-" + std::to_string(::getpid()) + "-5-1-0");
  write_text(live, "x");
  EXPECT_EQ(*interrupted_in_place_write(file), backup);
  // The next write replaces the file and removes what the killed run left.
  write_bytes_atomic(file, "complete\n");
  EXPECT_FALSE(interrupted_in_place_write(file));
  EXPECT_FALSE(fs::exists(backup));
  EXPECT_TRUE(fs::exists(live)) << "a live process's backup is not touched";
  EXPECT_EQ(slurp(dir / "other.obj"), "complete\n");
  fs::remove_all(dir);
}

TEST(AtomicLinks, LeftoversOfDeadProcessesAreRemovedByTheNextWrite) {
  const fs::path dir = temp_dir();
  const fs::path file = dir / "out.png";
  write_text(file, "old");
  const long pid = dead_pid();
  const fs::path dead = dir / (".out.png.surf2d-tmp-" + std::to_string(pid) + "-3");
  const fs::path dead_old_style = dir / (".out.png.tmp-" + std::to_string(pid) + "-0-12345");
  const fs::path live = dir / (".out.png.surf2d-tmp-" + std::to_string(::getpid()) + "-999");
  const fs::path other = dir / (".other.png.surf2d-tmp-" + std::to_string(pid) + "-0");
  for (const fs::path& p : {dead, dead_old_style, live, other}) write_text(p, "half a PNG");
  EXPECT_EQ(leftover_temporaries(file).size(), 2u);
  write_bytes_atomic(file, "new");
  EXPECT_EQ(slurp(file), "new");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_old_style));
  EXPECT_TRUE(fs::exists(live)) << "another write in progress";
  EXPECT_TRUE(fs::exists(other)) << "another file's temporary";
  fs::remove_all(dir);
}

}  // namespace
