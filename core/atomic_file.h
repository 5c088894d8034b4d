#pragma once
// Atomic file writing: the new content goes to a uniquely named temporary
// file in the target's directory, is flushed and fsync'ed, and is renamed
// over the target. On any failure the temporary file is removed, the previous
// file (if any) is untouched, and IoError names the path and the reason.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace surf2d {

/// Runs `writer` on an in-memory stream, then writes the bytes atomically to
/// `path`. An exception thrown by `writer` propagates unchanged and nothing is
/// written. A stream left in a failed state by `writer` throws IoError.
void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer);

/// Writes `bytes` atomically to `path` (temp file + fsync + rename). An
/// existing target keeps its permission bits. Throws IoError.
void write_bytes_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace surf2d
