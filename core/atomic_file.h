#pragma once
// Atomic file writing: the new content goes to a uniquely named temporary
// file in the target's directory (".NAME.surf2d-tmp-PID-N": hidden, and never
// ending in the target's extension, so no glob of outputs takes it), is
// flushed and fsync'ed, and is renamed over the target. On any failure the
// temporary file is removed, the previous file (if any) is untouched, and
// IoError names the path and the reason.
//
// Links: a symbolic link is followed to the file it names, which is replaced
// atomically (the link stays a link). A file with other hard links cannot be
// replaced without detaching them, so it is rewritten in place after its
// previous content has been saved (fsync'ed) beside it as
// ".NAME.surf2d-backup-PID-SIZE-HASH-N"; the backup is removed once the new
// content is durable, and interrupted_in_place_write() finds one a killed
// run left behind.
//
// Leftovers: a run killed (SIGKILL, power loss) before its rename leaves its
// temporary; the next write to the same file removes every temporary and
// backup of that file whose process is gone, after its own write succeeded.
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string_view>
#include <vector>

namespace surf2d {

/// Runs `writer` on an in-memory stream, then writes the bytes atomically to
/// `path`. An exception thrown by `writer` propagates unchanged and nothing is
/// written. A stream left in a failed state by `writer` throws IoError.
void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer);

/// Writes `bytes` atomically to `path` (temp file + fsync + rename; through
/// links as above). An existing target keeps its permission bits (and, for
/// root, its owner). Throws IoError.
void write_bytes_atomic(const std::filesystem::path& path, std::string_view bytes);

/// The file a write to `path` replaces: `path` with symbolic links followed
/// (a dangling link gives the path it points to). Throws IoError for a loop.
std::filesystem::path resolve_write_target(const std::filesystem::path& path);

/// Temporaries and backups of `target` (a resolved path) left by processes
/// that are gone.
std::vector<std::filesystem::path> leftover_temporaries(const std::filesystem::path& target);

/// The backup an interrupted in-place write of `path` (a hard-linked file)
/// left, when the file does not hold that write's complete content (it may be
/// truncated: the backup holds its previous version); nullopt otherwise.
std::optional<std::filesystem::path> interrupted_in_place_write(const std::filesystem::path& path);

}  // namespace surf2d
