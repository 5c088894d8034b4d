// The reader of `surf2d offset`'s control meshes (offset/control_mesh_read.cpp:
// JSON, OBJ, ascii PLY) and the file-kind detection (core/file_kind.h) that
// routes such files: any bytes. Detection never throws; meshes that read
// write back as JSON to the same meshes (vertices, heights, weights, faces).
#include <cstring>

#include "core/file_kind.h"
#include "fuzz/harness.h"
#include "offset/control_mesh.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  try {
    (void)describe_file_kind(detect_file_kind(data));
  } catch (const std::exception& e) {
    fuzz::finding(std::string("detect_file_kind threw: ") + e.what());
  }
  std::vector<offset::ControlMesh> meshes;
  if (!fuzz::expect_input_errors([&] { meshes = offset::parse_control_meshes(data, fuzz::kInputName); })) return;
  fuzz::expect(!meshes.empty(), "no meshes but no error");
  std::vector<offset::ControlMesh> back;
  try {
    back = offset::parse_control_meshes(offset::control_meshes_to_json(meshes), "round-trip");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("control meshes that read do not read back after writing: ") + e.what());
  }
  fuzz::expect(back.size() == meshes.size(), "mesh count changed (round trip)");
  for (size_t k = 0; k < meshes.size(); ++k) {
    const auto &a = meshes[k], &b = back[k];
    fuzz::expect(a.mesh.positions == b.mesh.positions && a.heights == b.heights && a.weights == b.weights &&
                     a.mesh.face_offsets == b.mesh.face_offsets && a.mesh.face_vertices == b.mesh.face_vertices &&
                     a.name == b.name && a.rows == b.rows && a.side == b.side,
                 "mesh " + std::to_string(k) + " changed (round trip)");
    (void)offset::height_mesh(meshes);
  }
}
