#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "tests/core/scratch.h"

using namespace surf2d;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return test::temp_dir("surf2d_atomic_"); }
using test::slurp;

int count_entries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST(AtomicFile, WritesAndReplaces) {
  const fs::path dir = temp_dir();
  const fs::path p = dir / "out.txt";
  write_bytes_atomic(p, "first");
  EXPECT_EQ(slurp(p), "first");
  write_file_atomic(p, [](std::ostream& out) { out << "second " << 42; });
  EXPECT_EQ(slurp(p), "second 42");
  const std::string binary("a\0b\xff", 4);
  write_bytes_atomic(p, binary);
  EXPECT_EQ(slurp(p), binary);
  EXPECT_EQ(count_entries(dir), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, KeepsPermissions) {
  const fs::path dir = temp_dir();
  const fs::path p = dir / "perm.txt";
  write_bytes_atomic(p, "x");
  ASSERT_EQ(::chmod(p.c_str(), 0600), 0);
  write_bytes_atomic(p, "y");
  struct stat st{};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  fs::remove_all(dir);
}

TEST(AtomicFile, MissingDirectoryThrowsIoError) {
  const fs::path dir = temp_dir();
  const fs::path p = dir / "no" / "such" / "dir" / "out.txt";
  try {
    write_bytes_atomic(p, "x");
    FAIL() << "no exception";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p.string()), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

TEST(AtomicFile, ThrowingWriterLeavesOldContent) {
  const fs::path dir = temp_dir();
  const fs::path p = dir / "keep.txt";
  write_bytes_atomic(p, "old content");
  EXPECT_THROW(write_file_atomic(p,
                                 [](std::ostream& out) {
                                   out << "partial";
                                   throw std::runtime_error("writer failed");
                                 }),
               std::runtime_error);
  EXPECT_EQ(slurp(p), "old content");
  // A writer that leaves the stream failed is an IoError.
  EXPECT_THROW(write_file_atomic(p, [](std::ostream& out) { out.setstate(std::ios::badbit); }), IoError);
  EXPECT_EQ(slurp(p), "old content");
  EXPECT_EQ(count_entries(dir), 1);  // no temporary file left behind
  fs::remove_all(dir);
}

TEST(AtomicFile, TargetIsADirectory) {
  const fs::path dir = temp_dir();
  fs::create_directories(dir / "sub");
  EXPECT_THROW(write_bytes_atomic(dir / "sub", "x"), IoError);
  EXPECT_TRUE(fs::is_directory(dir / "sub"));
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectory) {
  // Nobody, not even root, can create files in /proc.
  EXPECT_THROW(write_bytes_atomic("/proc/surf2d_atomic_test.txt", "x"), IoError);
  EXPECT_FALSE(fs::exists("/proc/surf2d_atomic_test.txt"));
}
