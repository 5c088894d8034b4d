#pragma once
// A uniform grid of tiles over a rectangle, each tile holding the ascending
// ids of the primitives whose bounding box meets it (tiles on the border
// also hold what lies beyond the rectangle). The viewer's renderer uses it
// to find, in their original order, the triangles and overlay primitives a
// redraw rectangle needs. No OpenGL.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace surf2d::viewer {

/// Axis-aligned box in float coordinates (empty: x0 > x1).
struct FBox {
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  bool empty() const { return x0 > x1 || y0 > y1; }
  bool finite() const { return std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1); }
  void add(float x, float y) { x0 = x < x0 ? x : x0, y0 = y < y0 ? y : y0, x1 = x > x1 ? x : x1, y1 = y > y1 ? y : y1; }
  void add(const FBox& b) {
    if (!b.empty()) add(b.x0, b.y0), add(b.x1, b.y1);
  }
  bool meets(const FBox& b) const { return !(x1 < b.x0 || x0 > b.x1 || y1 < b.y0 || y0 > b.y1); }
};

class TileGrid {
 public:
  struct Range {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  ///< inclusive tile indices; empty when x1 < x0
    bool operator==(const Range&) const = default;
    bool contains(int tx, int ty) const { return tx >= x0 && tx <= x1 && ty >= y0 && ty <= y1; }
  };

  /// Empty grid of n x n tiles over `bounds` for ids 0..count-1.
  void reset(const FBox& bounds, int n, int count) {
    n_ = std::max(1, n);
    x0_ = bounds.empty() ? 0 : bounds.x0;
    y0_ = bounds.empty() ? 0 : bounds.y0;
    dx_ = bounds.empty() ? 1 : (bounds.x1 - bounds.x0) / n_;
    dy_ = bounds.empty() ? 1 : (bounds.y1 - bounds.y0) / n_;
    if (!(dx_ > 0) || !std::isfinite(dx_)) dx_ = 1;
    if (!(dy_ > 0) || !std::isfinite(dy_)) dy_ = 1;
    tiles_.assign(static_cast<size_t>(n_) * n_, {});
    stamp_.assign(static_cast<size_t>(std::max(0, count)), 0u);
    generation_ = 0;
  }
  /// Tiles a box meets (empty for an empty or non-finite box: such a
  /// primitive is never found).
  Range range(const FBox& b) const {
    Range r;
    if (b.empty() || !b.finite()) return r;
    auto cell = [&](float v, float o, float d) {
      return static_cast<int>(std::clamp(std::floor((v - o) / d), 0.0f, static_cast<float>(n_ - 1)));
    };
    r.x0 = cell(b.x0, x0_, dx_), r.x1 = cell(b.x1, x0_, dx_);
    r.y0 = cell(b.y0, y0_, dy_), r.y1 = cell(b.y1, y0_, dy_);
    return r;
  }
  /// Adds id with box b. O(tiles met) when ids are added in ascending order,
  /// else O(tile size) per tile.
  void add(int id, const FBox& b) { insert(id, range(b), Range{}); }
  /// id's box changed from `before` to `after`: moves it between tiles.
  void move(int id, const FBox& before, const FBox& after) {
    const Range o = range(before), r = range(after);
    if (o == r) return;
    for (int ty = o.y0; ty <= o.y1; ++ty)
      for (int tx = o.x0; tx <= o.x1; ++tx) {
        if (r.contains(tx, ty)) continue;
        auto& list = tiles_[static_cast<size_t>(ty) * n_ + tx];
        auto it = std::lower_bound(list.begin(), list.end(), id);
        if (it != list.end() && *it == id) list.erase(it);
      }
    insert(id, r, o);
  }
  /// Ascending ids whose box (box_of(id)) meets q, each once.
  template <class BoxOf>
  std::vector<int> query(const FBox& q, BoxOf&& box_of) {
    std::vector<int> out;
    const Range r = range(q);
    if (++generation_ == 0) {
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      generation_ = 1;
    }
    for (int ty = r.y0; ty <= r.y1; ++ty)
      for (int tx = r.x0; tx <= r.x1; ++tx)
        for (int id : tiles_[static_cast<size_t>(ty) * n_ + tx]) {
          if (stamp_[id] == generation_) continue;
          stamp_[id] = generation_;
          if (box_of(id).meets(q)) out.push_back(id);
        }
    std::sort(out.begin(), out.end());
    return out;
  }
  size_t bytes() const {
    size_t b = stamp_.size() * sizeof(std::uint32_t);
    for (const auto& t : tiles_) b += t.capacity() * sizeof(int) + sizeof(t);
    return b;
  }

 private:
  void insert(int id, const Range& r, const Range& skip) {
    for (int ty = r.y0; ty <= r.y1; ++ty)
      for (int tx = r.x0; tx <= r.x1; ++tx) {
        if (skip.contains(tx, ty)) continue;
        auto& list = tiles_[static_cast<size_t>(ty) * n_ + tx];
        if (list.empty() || list.back() < id) {
          list.push_back(id);
          continue;
        }
        auto it = std::lower_bound(list.begin(), list.end(), id);
        if (*it != id) list.insert(it, id);
      }
  }

  int n_ = 1;
  float x0_ = 0, y0_ = 0, dx_ = 1, dy_ = 1;
  std::vector<std::vector<int>> tiles_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t generation_ = 0;
};

}  // namespace surf2d::viewer
