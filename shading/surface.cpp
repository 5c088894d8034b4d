#include "shading/surface.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/fill_vector.h"
#include "shading/curve_geometry.h"
#include "subdivide/refiner.h"

namespace surf2d::shading {

offset::SideAttributes resolve_attributes(const offset::Drawing& d, const offset::ColumnSource& s, double* height) {
  const offset::DrawingCurve& dc = d.curves.at(s.curve);
  offset::SideAttributes a = dc.attributes[s.side].at(s.point);
  double h = dc.kind == offset::CurveKind::Slope
                 ? 0.5 * (dc.attributes[0][s.point].height + dc.attributes[1][s.point].height)
                 : a.height;
  if (s.junction) {
    const offset::SideAttributes& b = d.curves.at(s.partner_curve).attributes[s.partner_side].at(s.partner_point);
    if (s.averaged) {
      a = offset::junction_mean(a, b);
      h = a.height;
    } else {
      a.extent = 0;
      a.height = 0;
      h = 0;
    }
  } else if (s.fade) {
    h = 0;
  }
  if (height) *height = h;
  return a;
}

Surface::Surface(const offset::ControlMesh& control, const offset::Drawing& drawing, int levels, bool rgb)
    : control_(control), levels_(levels), rgb_(rgb) {
  build_topology(drawing);
}

void Surface::set_levels(int levels, const offset::Drawing& drawing) {
  if (levels == levels_) return;
  levels_ = levels;
  build_topology(drawing);
}

std::vector<int> Surface::curves() const {
  std::vector<int> out;
  for (const auto& c : control_.column_list) {
    if (c.source.curve >= 0) out.push_back(c.source.curve);
    if (c.source.partner_curve >= 0) out.push_back(c.source.partner_curve);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Surface::~Surface() = default;
Surface::Surface(Surface&&) noexcept = default;
Surface& Surface::operator=(Surface&&) noexcept = default;

void Surface::build_topology(const offset::Drawing& drawing) {
  const offset::ControlMesh& cm = control_;
  topo_ = Mesh{};
  topo_.positions = cm.mesh.positions;
  topo_.colors.assign(cm.mesh.num_vertices(), Color3{0, 0, 0});
  topo_.face_offsets = cm.mesh.face_offsets;
  topo_.face_vertices = cm.mesh.face_vertices;
  topo_.space = ColorSpace::SRGB;
  // Corner rule at fixed points (tagged corners, open ends) of boundary
  // curves inside the mesh's edge: sharp edges from the point along its columns.
  if (cm.side != 2) {
    const int nf = cm.mesh.num_faces();
    for (int f = 0; f < nf; ++f) {
      const auto face = cm.mesh.face(f);
      const int n = static_cast<int>(face.size());
      for (int k = 0; k < n; ++k) {
        const int v = face[k];
        if (cm.vertex_row[v] != 0) continue;
        const offset::ColumnSource& src = cm.column_list[cm.vertex_column[v]].source;
        if (src.curve < 0) continue;
        const offset::DrawingCurve& dc = drawing.curves.at(src.curve);
        if (dc.kind != offset::CurveKind::Boundary || !is_fixed_point(dc.curve, src.point)) continue;
        for (int w : {face[(k + 1) % n], face[(k + n - 1) % n]}) {
          if (cm.vertex_row[w] != 1) continue;
          if (!(cm.column_list[cm.vertex_column[w]].base == cm.mesh.positions[v])) continue;
          topo_.set_sharpness(v, w, kInfiniteSharpness);
        }
      }
    }
  }
  RefineOptions o;
  o.scheme = Scheme::CatmullClark;
  o.levels = levels_;
  o.corner_rule = CornerRule::Sharp;
  o.limit = true;
  o.threads = 1;
  refiner_ = std::make_unique<Refiner>(topo_, o);
  const int L = levels_;
  face_offsets_.assign(refiner_->face_offsets(L).begin(), refiner_->face_offsets(L).end());
  face_vertices_.assign(refiner_->face_vertices(L).begin(), refiner_->face_vertices(L).end());
}

namespace {

// The refinement's buffers, kept per thread (the surfaces stage evaluates
// one surface after another on each thread): no allocation and no zero
// fill per evaluation. Refiner::apply() and limit() write every value of
// their destination.
struct EvalScratch {
  FillVector<double> a, b;
};
EvalScratch& eval_scratch() {
  thread_local EvalScratch s;
  return s;
}

}  // namespace

void Surface::evaluate() {
  const offset::ControlMesh& cm = control_;
  const int nv = cm.mesh.num_vertices();
  const int width = 2 + channels();
  EvalScratch& sc = eval_scratch();
  FillVector<double>*cur = &sc.a, *next = &sc.b;
  cur->resize(static_cast<size_t>(nv) * width);  // (every value written below)
  for (int v = 0; v < nv; ++v) {
    double* p = cur->data() + static_cast<size_t>(v) * width;
    p[0] = cm.mesh.positions[v].x;
    p[1] = cm.mesh.positions[v].y;
    p[2] = cm.heights[v];
    if (rgb_) {
      const Color3& c = cm.column_list[cm.vertex_column[v]].a.color;
      p[3] = c[0];
      p[4] = c[1];
      p[5] = c[2];
    }
  }
  for (int k = 0; k < levels_; ++k) {
    next->resize(static_cast<size_t>(refiner_->num_vertices(k + 1)) * width);
    refiner_->apply(k, Channel::Color, *cur, *next, width);
    std::swap(cur, next);
  }
  next->resize(cur->size());
  refiner_->limit(levels_, Channel::Color, *cur, *next, width);
  const int n = refiner_->num_vertices(levels_);
  positions_.resize(n);
  values_.resize(static_cast<size_t>(n) * channels());
  bounds_ = Box2{};
  for (int v = 0; v < n; ++v) {
    const double* p = next->data() + static_cast<size_t>(v) * width;
    positions_[v] = {p[0], p[1]};
    bounds_.add(positions_[v]);
    for (int c = 0; c < channels(); ++c) values_[static_cast<size_t>(v) * channels() + c] = p[2 + c];
  }
}

bool Surface::set_columns(const std::vector<offset::Column>& columns, const offset::Drawing& drawing) {
  offset::ControlMesh next = offset::reassemble(control_, columns);
  const bool same = next.mesh.face_offsets == control_.mesh.face_offsets &&
                    next.mesh.face_vertices == control_.mesh.face_vertices &&
                    next.mesh.num_vertices() == control_.mesh.num_vertices();
  control_ = std::move(next);
  if (!same) build_topology(drawing);
  evaluate();
  return !same;
}

ValueMesh Surface::value_mesh() const {
  ValueMesh m;
  m.positions = positions_;
  m.values = values_;
  m.channels = channels();
  m.face_offsets = face_offsets_;
  m.face_vertices = face_vertices_;
  return m;
}

}  // namespace surf2d::shading
