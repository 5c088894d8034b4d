// A native mesh file with its multi-resolution edits (edits/mesh_file.cpp:
// duplicate-key check, "edits", "page", the halfedge reader, validation): any bytes
// as a *.gmesh.json file. A file that reads must write back to a file that
// reads back to the same mesh and edits.
#include "edits/mesh_file.h"
#include "fuzz/mesh_target.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  using namespace surf2d;
  MeshWithEdits file;
  Warnings warnings;
  if (!fuzz::expect_input_errors([&] { file = parse_mesh_with_edits(data, FileFormat::Json, fuzz::kInputName, &warnings); }))
    return;
  for (const std::string& w : warnings) fuzz::check_message(w, "");
  const std::string text = format_mesh_with_edits(file.mesh, file.edits, file.page);
  MeshWithEdits back;
  try {
    back = parse_mesh_with_edits(text, FileFormat::Json, "round-trip");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("a mesh file that reads does not read back after writing: ") + e.what());
  }
  fuzz::expect_same_mesh(file.mesh, back.mesh, true, "gmesh.json with edits");
  fuzz::expect(file.edits == back.edits, "the edits changed in a write/read round trip");
  fuzz::expect(file.page.has_value() == back.page.has_value() &&
                   (!file.page || (file.page->x0 == back.page->x0 && file.page->y0 == back.page->y0 &&
                                   file.page->x1 == back.page->x1 && file.page->y1 == back.page->y1 &&
                                   file.page->width_px == back.page->width_px &&
                                   file.page->height_px == back.page->height_px)),
               "the page changed in a write/read round trip");
}
