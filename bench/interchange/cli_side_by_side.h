#pragma once
// surf2d_bench_interchange --against OTHER_SURF2D: `surf2d convert MESH
// OUT.pdf` of the 10k-face meshes by this build's surf2d and by another
// build's (a baseline), alternating run by run in the same process, with
// wall and CPU times (the child's user + sys), sizes, peak memory, ratios
// and the issue #13 target lines for both.
#include <string>

namespace surf2d::bench {

/// Runs the comparison; returns the process exit code (0, or 2 when a
/// command failed). `ours` is this build's surf2d.
int convert_side_by_side(const std::string& ours, const std::string& other, int runs);

}  // namespace surf2d::bench
