#pragma once
// The candidates of one particle as a few windows of contiguous slots.
//
// For a particle at x_i with search radius R, the walk visits the rows of cells
// along x whose (y, z) cross-section comes closer than R (a sphere, not the
// 3^d cube of cells), and trims each row to the fine x cells that reach
// |dx| < sqrt(R^2 - d_perp^2). A row of consecutive x cells is one contiguous
// run of slots, so every window is a plain [begin, end) range that a vector
// loop (or a team's vector lanes) sweeps without gathers. R is the particle's
// own: any radius works on any grid, which is what lets h vary freely.
//
// Images: on a periodic axis a window may hold j's image shifted by the box
// length; on a wall axis j's mirror ghost across the wall. Either way the
// separation is dx_d = shift[d] + sign[d] * x_j[d] (sign -1: shifted copy,
// +1: mirror ghost) and bit d of `mirror` says j's image is mirrored along d
// (its velocity component d flips). With R <= half a periodic box no pair is
// within R through two images, so each neighbour appears exactly once.
#include "neighbors/cell_grid.hpp"

namespace ksph {

template <int Dim>
struct Window {
  int begin, end;  // candidate slots
  double shift[Dim];
  double sign[Dim];
  int mirror;
  int cell[Dim];  // the row's cell on axes 1.. (axis 0: the window spans cells)
  int wrap[Dim];  // j's image lies `wrap` box lengths beyond j along each periodic axis
};

namespace detail {

// Cells c0..c1 along one axis hold the x_j whose image (dx = x_i + add + sign x_j) is within R.
struct AxisImage {
  double add, sign;
  int mirror, wrap;
  int c0, c1;
};

template <int Dim>
KOKKOS_INLINE_FUNCTION int axis_images(const CellGrid<Dim>& g, int d, double xi, double R,
                                       AxisImage (&out)[3]) {
  const double lo = g.lo[d], hi = g.lo[d] + g.extent[d];
  int k = 0;
  auto image = [&](double add, double sign, int mirror, int wrap) {
    const double centre = sign < 0.0 ? xi + add : -(xi + add);
    const double a = math::max(centre - R, lo), b = math::min(centre + R, hi);
    if (a <= b) out[k++] = AxisImage{add, sign, mirror, wrap, g.coord(a, d), g.coord(b, d)};
  };
  if (g.periodic[d]) {  // dx = x_i - (x_j - add): the image x_j + L has add = -L
    image(-g.extent[d], -1.0, 0, 1);
    image(0.0, -1.0, 0, 0);
    image(g.extent[d], -1.0, 0, -1);
  } else {
    image(0.0, -1.0, 0, 0);
    if (g.wall[d]) {
      image(-2.0 * lo, 1.0, 1 << d, 0);
      image(-2.0 * hi, 1.0, 1 << d, 0);
    }
  }
  return k;
}

// Rows: axes Dim-1 .. 1 pick cells (pruned by the distance of their image from
// x_i across the row), axis 0 cuts the window. `rest` is the linear index of
// the cells chosen so far; `eps` widens every test by round-off.
KSPH_EXEC_CHECK_DISABLE
template <int Dim, int D, class Offsets, class Visit>
KOKKOS_INLINE_FUNCTION void walk_rows(const CellGrid<Dim>& g, const Offsets& offsets, const double (&xi)[Dim],
                                      double R2, double perp2, int rest, double eps, Window<Dim>& w,
                                      Visit& visit) {
  AxisImage im[3];
  if constexpr (D == 0) {
    const double Rx = math::sqrt(R2 - perp2) + eps;
    const int k = axis_images(g, 0, xi[0], Rx, im);
    const int base = rest * g.n[0];
    const int outer = w.mirror;
    for (int t = 0; t < k; ++t) {
      w.begin = offsets(base + im[t].c0);
      w.end = offsets(base + im[t].c1 + 1);
      if (w.begin == w.end) continue;
      w.shift[0] = xi[0] + im[t].add;
      w.sign[0] = im[t].sign;
      w.mirror = outer | im[t].mirror;
      w.wrap[0] = im[t].wrap;
      visit(static_cast<const Window<Dim>&>(w));
    }
    w.mirror = outer;
  } else {
    const int k = axis_images(g, D, xi[D], math::sqrt(R2) + eps, im);
    const int outer = w.mirror;
    for (int t = 0; t < k; ++t) {
      const double s = xi[D] + im[t].add, sg = im[t].sign;
      w.shift[D] = s;
      w.sign[D] = sg;
      w.mirror = outer | im[t].mirror;
      w.wrap[D] = im[t].wrap;
      for (int c = im[t].c0; c <= im[t].c1; ++c) {
        w.cell[D] = c;
        const double e0 = s + sg * g.cell_lo(c, D), e1 = s + sg * g.cell_lo(c + 1, D);
        double gap =
            e0 > 0.0 && e1 > 0.0 ? math::min(e0, e1) : (e0 < 0.0 && e1 < 0.0 ? -math::max(e0, e1) : 0.0);
        gap = math::max(0.0, gap - eps);
        const double p2 = perp2 + gap * gap;
        if (p2 >= R2) continue;
        walk_rows<Dim, D - 1>(g, offsets, xi, R2, p2, rest * g.n[D] + c, eps, w, visit);
      }
    }
    w.mirror = outer;
  }
}

}  // namespace detail

// Calls visit(const Window<Dim>&) for every window of candidates within R of xi.
// A candidate in a window may still be farther than R: the caller tests r < R.
KSPH_EXEC_CHECK_DISABLE
template <int Dim, class Offsets, class Visit>
KOKKOS_INLINE_FUNCTION void for_each_window(const CellGrid<Dim>& g, const Offsets& offsets,
                                            const double (&xi)[Dim], double R, Visit&& visit) {
  Window<Dim> w{};
  const double eps = 1e-12 * (g.width + R);
  detail::walk_rows<Dim, Dim - 1>(g, offsets, xi, R * R, 0.0, 0, eps, w, visit);
}

}  // namespace ksph
