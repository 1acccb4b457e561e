#pragma once
// How much of the windows' work is real: candidates visited per neighbour
// found (the lanes a windows loop runs per pair it counts). A diagnostic pass,
// not on the hot path, over every `stride`-th particle.
#include "neighbors/neighbor_loop.hpp"

namespace ksph {

struct CandidateStats {
  double candidates = 0;  // slots in the windows, summed over particles
  double neighbours = 0;  // pairs within the pass's criterion (self excluded)
  double neighbours_per_particle = 0;
  double per_neighbour() const { return neighbours > 0 ? candidates / neighbours : 0.0; }
};

// radius(i): the search radius of i; counts(i, j, r2): whether the pair counts.
template <int Dim, class Space, class Radius, class Counts>
CandidateStats candidate_stats(const CellList<Dim, Space>& cells, const CoordView<Dim, Space>& x,
                               const Radius& radius, const Counts& counts, int stride = 1) {
  const CellGrid<Dim> g = cells.grid();
  const auto offsets = cells.offsets();
  CandidateStats st;
  Kokkos::parallel_reduce(
      "ksph::candidate_stats",
      Kokkos::RangePolicy<Space>(0, (static_cast<int>(cells.size()) + stride - 1) / stride),
      KOKKOS_LAMBDA(int k, double& cand, double& nb) {
        const int i = k * stride;
        double xi[Dim];
        for (int d = 0; d < Dim; ++d) xi[d] = x(i, d);
        const double R = radius(i);
        for_each_window(g, offsets, xi, R, [&](const Window<Dim>& w) {
          cand += w.end - w.begin;
          for (int j = w.begin; j < w.end; ++j) {
            double r2 = 0.0;
            for (int d = 0; d < Dim; ++d) {
              const double dx = w.shift[d] + w.sign[d] * x(j, d);
              r2 += dx * dx;
            }
            if ((j != i || w.mirror) && counts(i, j, r2)) nb += 1.0;
          }
        });
      },
      st.candidates, st.neighbours);
  const int sampled = (static_cast<int>(cells.size()) + stride - 1) / stride;
  st.neighbours_per_particle = sampled > 0 ? st.neighbours / sampled : 0.0;
  return st;
}

}  // namespace ksph
