// surf2d: the command-line tool (apps/cli.cpp does the work).
#include "apps/cli.h"
#include "core/heap.h"

int main(int argc, char** argv) {
  // Freed big blocks stay in the heap for the next phase (refinement ->
  // tessellation -> rasteriser -> PNG) instead of going back to the kernel and
  // coming back as fresh zero-filled pages (core/heap.h); a one-shot process
  // loses nothing by keeping them.
  surf2d::keep_freed_memory(surf2d::kKeepFreedMemoryCommand);
  return surf2d::app::run_cli(argc, argv);
}
