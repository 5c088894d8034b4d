#pragma once
// The memory limit every surf2d program refuses work beyond, and peak
// estimates to hold against it (moved here from apps/memory_guard.h so that
// the viewer, which does not link the command's code, refuses the same way).
//
// The limit is SURF2D_MEMORY_LIMIT (bytes, or with a suffix K, M, G or T of
// powers of 1024, e.g. "4G") when set, else 80 % of the machine's physical
// memory. apps/memory_guard.h builds the commands' refusals on it; the
// viewer's Cornsweet mode (viewer/cornsweet_session.h) estimates a photo's
// pipeline from its header before decoding it.
#include <string>
#include <utility>
#include <vector>

namespace surf2d {

/// The limit in bytes (see above). Throws ArgumentError for a malformed
/// SURF2D_MEMORY_LIMIT.
double memory_limit();

/// Where memory_limit() comes from, for messages: " (SURF2D_MEMORY_LIMIT)" or
/// " (80 % of this machine's memory; SURF2D_MEMORY_LIMIT sets it)".
std::string memory_limit_source();

/// A peak estimate: the parts that are alive at the same time.
class MemoryEstimate {
 public:
  /// Adds a part ("refinement to level 4: 1.2 M faces"); parts of 0 bytes or less are left out.
  MemoryEstimate& add(const std::string& what, double bytes);
  double bytes() const { return bytes_; }
  /// "part: 1.2 GiB; part: 3.4 MiB", largest first.
  std::string breakdown() const;

 private:
  double bytes_ = 0;
  std::vector<std::pair<std::string, double>> parts_;
};

/// "12.3 MiB", "4.00 GiB".
std::string format_bytes(double bytes);

}  // namespace surf2d
