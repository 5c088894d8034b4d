#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <sstream>
#include <string>

#include "core/errors.h"

namespace surf2d {
namespace {

std::string errno_text(int err) { return std::strerror(err); }

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int err) {
  throw IoError("cannot write '" + path.string() + "': " + what + ": " + errno_text(err));
}

// Closes the descriptor and removes the temporary file unless released.
struct TempFile {
  int fd = -1;
  std::string name;
  bool keep = false;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!keep && !name.empty()) ::unlink(name.c_str());
  }
};

}  // namespace

void write_bytes_atomic(const std::filesystem::path& path, std::string_view bytes) {
  if (path.empty()) throw IoError("cannot write a file with an empty name");
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const std::string base = path.filename().string();
  if (base.empty() || base == "." || base == "..")
    throw IoError("cannot write '" + path.string() + "': not a file name");

  struct stat target{};
  const bool target_exists = ::stat(path.c_str(), &target) == 0;
  if (target_exists && S_ISDIR(target.st_mode))
    throw IoError("cannot write '" + path.string() + "': it is a directory");

  static std::atomic<unsigned> counter{0};
  TempFile tmp;
  for (int attempt = 0; attempt < 100 && tmp.fd < 0; ++attempt) {
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    std::string name = (dir / ("." + base + ".tmp-" + std::to_string(::getpid()) + "-" +
                               std::to_string(counter++) + "-" + std::to_string(stamp % 100000)))
                           .string();
    const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      tmp.fd = fd;
      tmp.name = std::move(name);
    } else if (errno != EEXIST) {
      fail(path, "cannot create a temporary file in '" + dir.string() + "'", errno);
    }
  }
  if (tmp.fd < 0) fail(path, "cannot create a unique temporary file", EEXIST);

  const char* data = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(tmp.fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, "write failed", errno);
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  if (target_exists) ::fchmod(tmp.fd, target.st_mode & 07777);
  if (::fsync(tmp.fd) != 0 && errno != EINVAL && errno != EROFS) fail(path, "fsync failed", errno);
  const int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) fail(path, "close failed", errno);
  if (::rename(tmp.name.c_str(), path.c_str()) != 0) fail(path, "rename failed", errno);
  tmp.keep = true;
  // Best effort: make the rename durable.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer) {
  std::ostringstream out;
  writer(out);
  if (!out) throw IoError("cannot write '" + path.string() + "': the output stream failed while formatting");
  write_bytes_atomic(path, out.view());
}

}  // namespace surf2d
