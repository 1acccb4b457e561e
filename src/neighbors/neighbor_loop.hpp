#pragma once
// The one neighbour loop. Gather-style: every particle sums over the candidates
// in its 3^Dim cell stencil, so no atomics and no dependence on the thread count.
// A physics term plugs in as a small Pair functor:
//
//   struct Pair {
//     using value_type = Acc;   // per-particle accumulator, value-initialised
//     KOKKOS_INLINE_FUNCTION bool active(int i) const;  // skip i when false
//     KOKKOS_INLINE_FUNCTION void interact(int i, int j, const double (&dx)[Dim],
//                                          double r2, int mirror, Acc& acc) const;
//     KOKKOS_INLINE_FUNCTION void finish(int i, const Acc& acc) const;
//   };
//
// interact() sees every candidate, j == i included, with dx = x_i - x_j' where
// j' is the image of j next to i's cell: shifted by the box length on periodic
// axes (the minimum image for every pair closer than the cell width), and
// reflected in the wall on wall axes (bit d of `mirror` set: j' is j's mirror
// ghost across the wall normal to axis d, so its velocity component d flips).
// Pair applies its own cutoff (r2 < H^2, H no larger than the grid's radius).
//
// Shape: a team per cell, TeamThreadRange over the cell's particles. Along x the
// stencil's cells are contiguous in memory, so each (y, z) row is one range of
// candidates per image.
#include <string>

#include "neighbors/cell_list.hpp"

namespace ksph {

// Pairs that visit every particle derive from this.
struct AllParticles {
  KOKKOS_INLINE_FUNCTION bool active(int) const { return true; }
};

namespace detail {

// One image of a run of cells along an axis: cells [lo, hi], and the candidate
// coordinate seen from particle i is x_i - (add_i + sign * x_j): dx = (x_i + add) + sign * x_j.
struct AxisImage {
  int lo, hi;
  double add;
  double sign;
  int mirror;
};

// The images along axis d around cell coordinate c. merge: adjacent cells with
// the same shift form one run (axis 0). Returns the count (at most 5).
template <int Dim>
KOKKOS_INLINE_FUNCTION int axis_images(const CellGrid<Dim>& g, int d, int c, bool merge,
                                       AxisImage (&out)[5]) {
  const int n = g.n[d];
  const double L = g.extent[d];
  int k = 0;
  auto push = [&](int lo, int hi, double add, double sign, int mirror) {
    if (merge && k > 0 && out[k - 1].hi + 1 == lo && out[k - 1].add == add && out[k - 1].sign == sign &&
        out[k - 1].mirror == mirror) {
      out[k - 1].hi = hi;
    } else {
      out[k++] = AxisImage{lo, hi, add, sign, mirror};
    }
  };
  if (g.periodic[d] && n < 3) {  // every cell, minimum image per pair
    for (int m = 0; m < n; ++m) push(m, m, 0.0, -1.0, 0);
  } else if (g.periodic[d]) {
    for (int o = -1; o <= 1; ++o) {
      int m = c + o;
      double add = 0.0;
      if (m < 0) m += n, add = L;
      if (m >= n) m -= n, add = -L;
      push(m, m, add, -1.0, 0);
    }
  } else {
    if (g.wall[d] && c == 0) push(0, 0, -2.0 * g.lo[d], 1.0, 1 << d);
    for (int m = (c > 0 ? c - 1 : 0); m <= (c < n - 1 ? c + 1 : n - 1); ++m) push(m, m, 0.0, -1.0, 0);
    if (g.wall[d] && c == n - 1) push(n - 1, n - 1, -2.0 * (g.lo[d] + L), 1.0, 1 << d);
  }
  return k;
}

}  // namespace detail

template <int Dim, class Space, class Pair>
void for_each_neighbor(const std::string& name, const CellList<Dim, Space>& cells,
                       const VectorView<Dim, Space>& x, const Pair& pair) {
  using Policy = Kokkos::TeamPolicy<Space, Kokkos::Schedule<Kokkos::Dynamic>>;
  using Member = typename Policy::member_type;
  using Acc = typename Pair::value_type;
  using detail::AxisImage;
  const CellGrid<Dim> g = cells.grid();
  const auto offsets = cells.offsets();
  const auto perm = cells.permutation();
  const bool reordered = cells.reordered();
  if (cells.size() == 0) return;

  Kokkos::parallel_for(
      name, Policy(g.total, Kokkos::AUTO), KOKKOS_LAMBDA(const Member& team) {
        const int cell = team.league_rank();
        const int begin = offsets(cell), end = offsets(cell + 1);
        if (begin == end) return;
        int cc[Dim];
        g.coords(cell, cc);

        AxisImage img[Dim][5];
        int nimg[Dim];
        bool wrap_pairs[Dim];  // short periodic axes: minimum image per pair instead of a shift
        bool any_wrap = false;
        int rows = 1;
        for (int d = 0; d < Dim; ++d) {
          nimg[d] = detail::axis_images(g, d, cc[d], d == 0, img[d]);
          wrap_pairs[d] = g.periodic[d] && g.n[d] < 3;
          any_wrap = any_wrap || wrap_pairs[d];
          if (d > 0) rows *= nimg[d];
        }

        Kokkos::parallel_for(Kokkos::TeamThreadRange(team, begin, end), [&](int k) {
          const int i = reordered ? k : perm(k);
          if (!pair.active(i)) return;
          double xi[Dim];
          for (int d = 0; d < Dim; ++d) xi[d] = x(i, d);
          Acc acc{};
          for (int row = 0; row < rows; ++row) {
            int nb[Dim];
            double xs[Dim], sg[Dim];
            int mirror = 0;
            int r = row;
            for (int d = 1; d < Dim; ++d) {
              const AxisImage& e = img[d][r % nimg[d]];
              r /= nimg[d];
              nb[d] = e.lo;
              xs[d] = xi[d] + e.add;
              sg[d] = e.sign;
              mirror |= e.mirror;
            }
            for (int run = 0; run < nimg[0]; ++run) {
              const AxisImage& e = img[0][run];
              xs[0] = xi[0] + e.add;
              sg[0] = e.sign;
              const int mir = mirror | e.mirror;
              nb[0] = e.lo;
              const int s_begin = offsets(g.linear(nb));
              nb[0] = e.hi;
              const int s_end = offsets(g.linear(nb) + 1);
              for (int s = s_begin; s < s_end; ++s) {
                const int j = reordered ? s : perm(s);
                double dx[Dim];
                double r2 = 0.0;
                for (int d = 0; d < Dim; ++d) {
                  dx[d] = xs[d] + sg[d] * x(j, d);
                  if (any_wrap && wrap_pairs[d]) dx[d] = g.wrap(dx[d], d);
                  r2 += dx[d] * dx[d];
                }
                pair.interact(i, j, dx, r2, mir, acc);
              }
            }
          }
          pair.finish(i, acc);
        });
      });
}

}  // namespace ksph
