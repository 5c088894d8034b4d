// surf2d: the command-line tool (apps/cli.cpp does the work).
#include <malloc.h>

#include "apps/cli.h"

int main(int argc, char** argv) {
  // Freed big blocks stay in the heap for the next phase (refinement ->
  // tessellation -> rasteriser -> PNG) instead of going back to the kernel and
  // coming back as fresh zero-filled pages (glibc's default for blocks above
  // 128 KiB); a one-shot process loses nothing by keeping them.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  return surf2d::app::run_cli(argc, argv);
}
