#include "core/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"

namespace surf2d {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTempTag = ".surf2d-tmp-";
constexpr const char* kBackupTag = ".surf2d-backup-";

std::string errno_text(int err) { return std::strerror(err); }

[[noreturn]] void fail(const fs::path& path, const std::string& what, int err) {
  throw IoError("cannot write '" + path.string() + "': " + what + ": " + errno_text(err));
}

// Closes the descriptor and removes the file unless released.
struct OwnedFile {
  int fd = -1;
  std::string name;
  bool keep = false;
  ~OwnedFile() {
    if (fd >= 0) ::close(fd);
    if (!keep && !name.empty()) ::unlink(name.c_str());
  }
};

void write_all(int fd, std::string_view bytes, const fs::path& path) {
  const char* data = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, "write failed", errno);
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
}

void sync_or_fail(int fd, const fs::path& path) {
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) fail(path, "fsync failed", errno);
}

void sync_directory(const fs::path& dir) {  // best effort: make a rename durable
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::optional<std::string> read_whole(const fs::path& p, size_t limit) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::string out;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buf, static_cast<size_t>(n));
    if (out.size() > limit) break;
  }
  ::close(fd);
  return out;
}

bool process_alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

/// Parses "<pid>-<rest>" at the start of `s`; the pid, or -1.
long leading_pid(std::string_view s) {
  long pid = 0;
  size_t i = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9' && i < 10) pid = pid * 10 + (s[i++] - '0');
  return i > 0 && i < s.size() && s[i] == '-' ? pid : -1;
}

}  // namespace

fs::path resolve_write_target(const fs::path& path) {
  fs::path p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st{};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::vector<char> buf(static_cast<size_t>(st.st_size > 0 ? st.st_size : 255) + 1);
    const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size());
    if (n < 0) fail(path, "cannot read the symbolic link '" + p.string() + "'", errno);
    const fs::path target(std::string(buf.data(), static_cast<size_t>(n)));
    p = target.is_absolute() ? target : (p.has_parent_path() ? p.parent_path() : fs::path(".")) / target;
  }
  fail(path, "too many levels of symbolic links", ELOOP);
}

std::vector<fs::path> leftover_temporaries(const fs::path& target) {
  std::vector<fs::path> out;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string base = target.filename().string();
  DIR* d = ::opendir(dir.c_str());
  if (!d) return out;
  const std::string temp_prefix = "." + base + kTempTag, backup_prefix = "." + base + kBackupTag,
                    old_prefix = "." + base + ".tmp-";  // the naming of earlier versions
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n = e->d_name;
    for (const std::string& prefix : {temp_prefix, backup_prefix, old_prefix})
      if (n.size() > prefix.size() && n.compare(0, prefix.size(), prefix) == 0) {
        const long pid = leading_pid(n.substr(prefix.size()));
        if (pid > 0 && !process_alive(pid)) out.push_back(dir / std::string(n));
        break;
      }
  }
  ::closedir(d);
  return out;
}

std::optional<fs::path> interrupted_in_place_write(const fs::path& path) {
  const fs::path target = resolve_write_target(path);
  for (const fs::path& p : leftover_temporaries(target)) {
    const std::string n = p.filename().string();
    const std::string prefix = "." + target.filename().string() + kBackupTag;
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    // ".NAME.surf2d-backup-PID-SIZE-HASH-N": the write completed when the
    // target now has exactly the new content (only the backup's removal was
    // cut short).
    std::istringstream fields(n.substr(prefix.size()));
    long pid = 0;
    unsigned long long size = 0;
    unsigned long long hash = 0;
    char dash1 = 0, dash2 = 0;
    fields >> pid >> dash1 >> size >> dash2 >> std::hex >> hash;
    const std::optional<std::string> now = read_whole(target, size + 1);
    if (!fields.fail() && now && now->size() == size && fnv1a(*now) == hash) continue;
    return p;
  }
  return std::nullopt;
}

void write_bytes_atomic(const fs::path& requested, std::string_view bytes) {
  if (requested.empty()) throw IoError("cannot write a file with an empty name");
  // Through symbolic links to the file they name: the link stays a link.
  const fs::path path = resolve_write_target(requested);
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string base = path.filename().string();
  if (base.empty() || base == "." || base == "..")
    throw IoError("cannot write '" + requested.string() + "': not a file name");

  struct stat target{};
  const bool target_exists = ::stat(path.c_str(), &target) == 0;
  if (target_exists && S_ISDIR(target.st_mode))
    throw IoError("cannot write '" + requested.string() + "': it is a directory");

  // What killed runs left here for this file (their process is gone): removed
  // once this write has succeeded.
  const std::vector<fs::path> leftovers = leftover_temporaries(path);
  static std::atomic<unsigned> counter{0};

  if (target_exists && S_ISREG(target.st_mode) && target.st_nlink > 1) {
    // Other hard links name the same file: a rename would detach them, so
    // the file is rewritten in place. Its previous content is kept first in a
    // backup beside it (fsync'ed), named after the new content's size and
    // hash, and removed once the new content is durable; a write cut short
    // leaves the backup, which interrupted_in_place_write() then reports.
    if (::access(path.c_str(), W_OK) != 0) fail(requested, "cannot open it for writing", errno);
    const std::optional<std::string> old = read_whole(path, static_cast<size_t>(-1));
    if (!old) fail(requested, "cannot read the current content (to keep it while rewriting a hard-linked file)", errno);
    // ".NAME.surf2d-backup-PID-SIZE-HASH-N": interrupted_in_place_write()
    // reads the new content's size and hash back from the name.
    char tag[96];
    std::snprintf(tag, sizeof tag, "%ld-%zu-%llx-%u", static_cast<long>(::getpid()), bytes.size(),
                  static_cast<unsigned long long>(fnv1a(bytes)), counter++);
    OwnedFile backup;
    backup.name = (dir / ("." + base + kBackupTag + tag)).string();
    backup.fd = ::open(backup.name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (backup.fd < 0) {
      const int err = errno;
      backup.name.clear();
      fail(requested, "cannot create a backup beside it in '" + dir.string() + "'", err);
    }
    write_all(backup.fd, *old, requested);  // (a failure here removes the backup: the file is untouched)
    sync_or_fail(backup.fd, requested);
    sync_directory(dir);
    backup.keep = true;  // from here on the backup holds the only complete old version
    auto rewrite = [&](std::string_view content) {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd < 0) fail(requested, "cannot open it for writing", errno);
      OwnedFile out;
      out.fd = fd;
      write_all(fd, content, requested);
      if (::ftruncate(fd, static_cast<off_t>(content.size())) != 0) fail(requested, "ftruncate failed", errno);
      sync_or_fail(fd, requested);
    };
    try {
      rewrite(bytes);
    } catch (const IoError& e) {
      // Put the old content back; if even that fails the backup stays.
      try {
        rewrite(*old);
      } catch (const IoError&) {
        throw IoError(std::string(e.what()) + "; the file may be incomplete: its previous version is in " +
                      backup.name);
      }
      ::unlink(backup.name.c_str());
      throw;
    }
    ::unlink(backup.name.c_str());  // the new content is durable
  } else {
    OwnedFile tmp;
    for (int attempt = 0; attempt < 100 && tmp.fd < 0; ++attempt) {
      std::string name = (dir / ("." + base + kTempTag + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                             .string();
      const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd >= 0) {
        tmp.fd = fd;
        tmp.name = std::move(name);
      } else if (errno != EEXIST) {
        fail(requested, "cannot create a temporary file in '" + dir.string() + "'", errno);
      }
    }
    if (tmp.fd < 0) fail(requested, "cannot create a unique temporary file", EEXIST);
    write_all(tmp.fd, bytes, requested);
    if (target_exists) {
      ::fchmod(tmp.fd, target.st_mode & 07777);
      if ((target.st_uid != ::geteuid() || target.st_gid != ::getegid()) &&
          ::fchown(tmp.fd, target.st_uid, target.st_gid) != 0) {
        // best effort: only root can give the file back to its owner
      }
    }
    sync_or_fail(tmp.fd, requested);
    const int fd = tmp.fd;
    tmp.fd = -1;
    if (::close(fd) != 0) fail(requested, "close failed", errno);
    if (::rename(tmp.name.c_str(), path.c_str()) != 0) fail(requested, "rename failed", errno);
    tmp.keep = true;
    sync_directory(dir);
  }
  for (const fs::path& p : leftovers) ::unlink(p.c_str());
}

void write_file_atomic(const fs::path& path, const std::function<void(std::ostream&)>& writer) {
  std::ostringstream out;
  writer(out);
  if (!out) throw IoError("cannot write '" + path.string() + "': the output stream failed while formatting");
  write_bytes_atomic(path, out.view());
}

}  // namespace surf2d
