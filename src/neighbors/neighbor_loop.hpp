#pragma once
// The one neighbour loop. Gather-style: every particle sums over the candidates
// in its 3^Dim cell stencil, so no atomics and no dependence on the thread count.
// A physics term plugs in as a small Pair functor:
//
//   struct Pair {
//     using value_type = Acc;   // per-particle accumulator, value-initialised
//     KOKKOS_INLINE_FUNCTION void interact(int i, int j, const double (&dx)[Dim],
//                                          double r2, Acc& acc) const;
//     KOKKOS_INLINE_FUNCTION void finish(int i, const Acc& acc) const;
//   };
//
// interact() sees every candidate, j == i included, with dx = x_i - x_j taken to
// the image of j next to i's cell on periodic axes (the minimum image for every
// pair closer than the cell width); it applies its own cutoff (r2 < H^2, H no
// larger than the grid's radius).
//
// Shape: a team per cell, TeamThreadRange over the cell's particles. Along x the
// stencil's cells are contiguous in memory, so each (y, z) row is one range of
// candidates (at most two where a periodic axis wraps).
#include <string>

#include "neighbors/cell_list.hpp"

namespace ksph {

template <int Dim, class Space, class Pair>
void for_each_neighbor(const std::string& name, const CellList<Dim, Space>& cells,
                       const VectorView<Dim, Space>& x, const Pair& pair) {
  using Policy = Kokkos::TeamPolicy<Space, Kokkos::Schedule<Kokkos::Dynamic>>;
  using Member = typename Policy::member_type;
  using Acc = typename Pair::value_type;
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

        // Runs of cells along x: [lo, hi] inclusive, at most two, each with the
        // periodic shift that turns its particles into the images next to this cell.
        int run_lo[2], run_hi[2], nruns = 1;
        double run_shift[2] = {0.0, 0.0};
        const int nx = g.n[0];
        const double lx = g.extent[0];
        if (g.periodic[0] && nx < 3) {
          run_lo[0] = 0, run_hi[0] = nx - 1;  // every cell; the pair loop wraps along x
        } else if (!g.periodic[0]) {
          run_lo[0] = cc[0] > 0 ? cc[0] - 1 : 0, run_hi[0] = cc[0] < nx - 1 ? cc[0] + 1 : nx - 1;
        } else if (cc[0] == 0) {
          run_lo[0] = 0, run_hi[0] = 1, run_lo[1] = nx - 1, run_hi[1] = nx - 1, run_shift[1] = lx, nruns = 2;
        } else if (cc[0] == nx - 1) {
          run_lo[0] = 0, run_hi[0] = 0, run_shift[0] = -lx, run_lo[1] = nx - 2, run_hi[1] = nx - 1, nruns = 2;
        } else {
          run_lo[0] = cc[0] - 1, run_hi[0] = cc[0] + 1;
        }

        // Offsets along the other axes: -1, 0, +1, or every cell on a short periodic axis.
        int width[Dim], first[Dim];
        bool wrap_pairs[Dim];  // short periodic axes: minimum image per pair instead of a shift
        int rows = 1;
        for (int d = 0; d < Dim; ++d) {
          wrap_pairs[d] = g.periodic[d] && g.n[d] < 3;
          if (d == 0) continue;
          if (wrap_pairs[d]) {
            width[d] = g.n[d], first[d] = 0;
          } else if (g.periodic[d]) {
            width[d] = 3, first[d] = cc[d] - 1;
          } else {
            const int lo = cc[d] > 0 ? cc[d] - 1 : 0, hi = cc[d] < g.n[d] - 1 ? cc[d] + 1 : g.n[d] - 1;
            width[d] = hi - lo + 1, first[d] = lo;
          }
          rows *= width[d];
        }
        bool any_wrap = false;
        for (int d = 0; d < Dim; ++d) any_wrap = any_wrap || wrap_pairs[d];

        Kokkos::parallel_for(Kokkos::TeamThreadRange(team, begin, end), [&](int k) {
          const int i = reordered ? k : perm(k);
          double xi[Dim];
          for (int d = 0; d < Dim; ++d) xi[d] = x(i, d);
          Acc acc{};
          for (int row = 0; row < rows; ++row) {
            int nb[Dim];
            double xs[Dim];  // x_i plus the periodic shift of this row and run
            int r = row;
            for (int d = 1; d < Dim; ++d) {
              int c = first[d] + r % width[d];
              r /= width[d];
              xs[d] = xi[d];
              if (c < 0) c += g.n[d], xs[d] += g.extent[d];
              if (c >= g.n[d]) c -= g.n[d], xs[d] -= g.extent[d];
              nb[d] = c;
            }
            for (int run = 0; run < nruns; ++run) {
              xs[0] = xi[0] + run_shift[run];
              nb[0] = run_lo[run];
              const int s_begin = offsets(g.linear(nb));
              nb[0] = run_hi[run];
              const int s_end = offsets(g.linear(nb) + 1);
              for (int s = s_begin; s < s_end; ++s) {
                const int j = reordered ? s : perm(s);
                double dx[Dim];
                double r2 = 0.0;
                for (int d = 0; d < Dim; ++d) {
                  dx[d] = xs[d] - x(j, d);
                  if (any_wrap && wrap_pairs[d]) dx[d] = g.wrap(dx[d], d);
                  r2 += dx[d] * dx[d];
                }
                pair.interact(i, j, dx, r2, acc);
              }
            }
          }
          pair.finish(i, acc);
        });
      });
}

}  // namespace ksph
