#pragma once
// A count known at compile time (N > 0) or only at run time (N == 0), for
// kernels instantiated for a few small widths with a generic fallback (the
// subdivision stencils' primvar width, the rasteriser's channels):
//   StaticCount<3>::get(n) == 3 (a constant the compiler unrolls with);
//   StaticCount<0>::get(n) == n.
namespace surf2d {

template <int N>
struct StaticCount {
  static constexpr int get(int) { return N; }
};
template <>
struct StaticCount<0> {
  static int get(int n) { return n; }
};

}  // namespace surf2d
