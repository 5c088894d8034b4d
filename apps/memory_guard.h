#pragma once
// The memory guard of the `surf2d` commands. Before its expensive work every
// command (check, render, refine, edit, convert, offset, montage) estimates
// the peak memory of the whole process (its resident set: the libraries, the
// file's text and parse, the mesh, the refinement, the image, ...) from the
// input's size and counts and from the options, and refuses when the
// estimate exceeds the limit: exit 1, with the estimate, what it is made of,
// the limit and what to change. Nothing large is allocated before.
//
// The limit is SURF2D_MEMORY_LIMIT (bytes, or with a suffix K, M, G or T of
// powers of 1024, e.g. "4G") when set, else 80 % of the machine's physical
// memory. With SURF2D_MEMORY_REPORT=1 every estimate is printed to stderr
// ("surf2d: memory: estimated peak 123.4 MiB (...)"); tests/apps/memory_test.cpp
// compares them with the measured peaks (the estimate must be at least the
// measured peak and at most about twice it).
//
// The models (bytes per element) were measured with the peak resident set of
// the commands on meshes of 10^3 to 10^6 faces (tests/apps/memory_test.cpp).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/memory_limit.h"
#include "halfedge/mesh.h"
#include "subdivide/refine.h"

namespace surf2d::app {

// The limit and the estimate (core/memory_limit.h, shared with the viewer).
using surf2d::format_bytes;
using surf2d::memory_limit;
using surf2d::MemoryEstimate;

/// Who asked for the work, for the refusal: an option (a usage error, exit 2)
/// or the file (bad input, exit 1). `prefix` starts the message ("--level
/// 12", "in.gmesh.json: the edit of level 12 vertex 3 needs 12 refinement
/// levels"), `suffix` ends it.
struct Blame {
  bool usage = false;
  std::string prefix, suffix;
  /// What to do, instead of the command's memory hint (when the hint's
  /// options cannot help at this stage).
  std::optional<std::string> hint;
};

/// Prints the estimate when SURF2D_MEMORY_REPORT is set (`stage` says which
/// part of the command it covers); throws InputError (ArgumentError when
/// blame.usage) naming the command line (diagnostics.h), the estimate, the
/// limit and the command's memory hint when it exceeds memory_limit().
void guard_memory(const MemoryEstimate& estimate, const std::string& stage, const Blame& blame = {});

/// Adds refine_bytes() as "the refinement to level N, which would have V
/// vertices and F faces"; returns F.
long long add_refinement(MemoryEstimate& estimate, const Mesh& mesh, const RefineOptions& options, double factor = 1);
/// Vector export's patches per face of the patch level (lattice, colour
/// grids, splits, the writer's buffers), beyond the refinement's own term:
/// measured peaks minus the rest came to 1.5 KiB (a 360k-quad level 1) and
/// 4.9 KiB (the 540k faces of a 20k-triangle grid's level 2, more of them
/// split); 5.5 KiB a face keeps the estimate above both.
inline constexpr double kVectorBytesPerPatchFace = 5632;

/// Largest mesh or drawing file any command reads (2 GiB).
inline constexpr double kMaxInputFileBytes = 2.0 * 1024 * 1024 * 1024;

// The parts (bytes).
/// The process before any work: code, libraries, thread pools.
double baseline_bytes();
/// Parsing and validating an OBJ, PLY or OFF file of `file_bytes` bytes (the
/// readers' arrays, the mesh, validation), beyond the text itself; JSON files
/// are estimated from their DOM (core/json_read.h).
double read_mesh_bytes(const std::filesystem::path& path, double file_bytes);
/// The mesh itself, once read.
double mesh_bytes(const Mesh& mesh);
/// refine() of `mesh` with `options` (topology, tables, primvars, the result).
double refine_bytes(const Mesh& mesh, const RefineOptions& options);
/// analyze() (an OpenMesh copy of the mesh).
double analysis_bytes(const Mesh& mesh);
/// The refined mesh converted and formatted for writing (to_mesh + text).
double write_refined_bytes(const Mesh& mesh, const RefineOptions& options);
/// Rasterising and encoding a width x height image (PNG, 8 or 16 bits).
double image_bytes(int width, int height, int bit_depth);
/// An adaptive tessellation of that size and its rasteriser set-up.
double tessellation_bytes(long long vertices, long long faces);
/// Rasterising straight into a PNG's rows and encoding them (render_png()).
double png_bytes(int width, int height, int bit_depth);

}  // namespace surf2d::app
