#pragma once
// Face-varying colours (colour seams without geometric creases), refined as
// OpenSubdiv refines face-varying data (Vtr::FVarLevel / FVarRefinement).
//
// Model: the channel is a mesh of its own, the *value mesh*. Its vertices are
// the channel's values: at each control vertex, the corners that share a
// colour source (the vertex colour or one corner-colour table entry,
// halfedge/mesh.h CornerColors) and are adjacent around the vertex form one
// value; its faces are the control faces with their corners renumbered to
// values. Where two faces disagree about a value at either end of their
// shared edge, the value mesh has two boundary edges instead of one interior
// edge: a colour seam is a boundary of the value mesh, and each side is
// refined with the scheme's own boundary rules (crease rules for
// Catmull-Clark; the univariate colour rules for the ternary and binary
// special steps, so Conditions 1-2 of ch. 6 hold on each side). The value
// mesh keeps the geometry's crease and corner sharpness, so away from the
// seams the colour follows exactly the rules of the vertex colours.
//
// OpenSubdiv's linear-interpolation options (FVarInterpolation) become
// infinite corner sharpness on values of the value mesh (refined with
// CornerRule::Smooth; the geometry's sharp corners are such values too), as
// FVarLevel::completeTopologyFromFaceValues() tags them:
//   none:          nothing more (seams and their corners are smooth boundary curves);
//   corners_only:  values used by a single face at their vertex;
//   corners_plus1: also every value at a vertex with 3 or more values, and both
//                  values at a 2-value vertex when either side holds an
//                  infinitely sharp edge or is disjoint;
//   corners_plus2: plus1, both values when either is a corner, and seam ends
//                  inside the mesh (darts);
//   boundaries:    every value on a seam or on the mesh boundary (and darts);
//   all:           every value and every edge (Catmull-Clark: bilinear colour).
// A value whose faces at its vertex are not adjacent (a disjoint span) becomes
// one value per span, each a sharp corner (OpenSubdiv sharpens such values).
// Not modelled: OpenSubdiv's "dependent" semi-sharpness (a semi-sharp edge
// on one side of a 2-value vertex making the other side semi-sharp too).
//
// Because every scheme numbers child faces and their corners per parent face
// (refine.h), the value mesh's level k has the same faces, corner by corner,
// as the geometry's level k: corner c of level k has value
// face_vertices(k)[c] of the value refiner.
#include <array>
#include <vector>

#include "halfedge/mesh.h"
#include "subdivide/refine.h"

namespace surf2d {

/// The value mesh of a control mesh's face-varying colours.
struct FVarMesh {
  /// One vertex per value (position = its control vertex's, colour = its
  /// source's sRGB colour); faces = the control faces, corner by corner;
  /// sharpness and corners as tagged above; no corner_colors of its own.
  Mesh mesh;
  std::vector<int> vertex;  ///< per value: its control vertex
  int seam_edges = 0;       ///< control edges across which the colour is discontinuous
  int seam_vertices = 0;    ///< control vertices with more than one value (or a seam end)
};

/// Builds the value mesh of `control` (validated; corner colours optional:
/// without them every vertex has one value). `corner_rule` is the geometry's
/// (RefineOptions::corner_rule); the value mesh is refined with
/// CornerRule::Smooth. O(C log C) for C corners.
FVarMesh build_fvar_mesh(const Mesh& control, CornerRule corner_rule);

/// Face-varying colours of one refined level.
struct FVarColors {
  std::vector<std::array<double, 3>> values;  ///< working-space colours, one per value
  std::vector<int> corners;                   ///< per face corner of the level: its value
  std::vector<int> vertex;                    ///< per value: its vertex of the level
};

/// The face-varying colours of `control` at level options.levels, evaluated
/// with the same scheme, levels, limit flag and threads as the geometry
/// (RefineOptions; interpolate_positions concerns positions only), in the
/// working space control.space. O(refined corners).
FVarColors refine_fvar_colors(const Mesh& control, const RefineOptions& options);

}  // namespace surf2d
