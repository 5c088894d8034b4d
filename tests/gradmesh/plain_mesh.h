#pragma once
// A mesh for the channel rasteriser's tests (tests/gradmesh): positions,
// `channels` values per vertex and polygon faces, viewed as a RasterMesh.
#include <initializer_list>
#include <vector>

#include "core/types.h"
#include "gradmesh/rasterize.h"

namespace surf2d {

/// A plain mesh: positions, `channels` values per vertex, polygon faces.
struct PlainMesh {
  int channels = 0;
  std::vector<Vec2> positions;
  std::vector<double> values;
  std::vector<int> face_offsets{0}, face_vertices;

  int add_vertex(Vec2 p, std::initializer_list<double> v) {
    positions.push_back(p);
    values.insert(values.end(), v.begin(), v.end());
    return static_cast<int>(positions.size()) - 1;
  }
  void add_face(std::initializer_list<int> f) {
    face_vertices.insert(face_vertices.end(), f.begin(), f.end());
    face_offsets.push_back(static_cast<int>(face_vertices.size()));
  }
  RasterMesh view() const {
    RasterMesh m;
    m.positions = positions;
    m.values = values.data();
    m.channels = channels;
    m.face_offsets = face_offsets;
    m.face_vertices = face_vertices;
    return m;
  }
};

}  // namespace surf2d
