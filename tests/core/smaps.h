#pragma once
// The kernel's view of this process's mappings (/proc/self/smaps), for the
// tests of core/huge_pages.h and core/heap.h.
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

namespace surf2d::test {

/// The VmFlags line of the mapping holding `p` ("" if none is found); " hg"
/// in it: madvise(MADV_HUGEPAGE) was given there.
inline std::string vm_flags_of(const void* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  std::ifstream f("/proc/self/smaps");
  std::string line;
  bool in = false;
  while (std::getline(f, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      in = a >= lo && a < hi;
      continue;
    }
    if (in && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

}  // namespace surf2d::test
