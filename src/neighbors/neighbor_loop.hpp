#pragma once
// The neighbour loop: one pass of an evaluator (neighbors/pair_contract.hpp)
// over the active particles, in a loop shape chosen per backend
// (neighbors/loop_shape.hpp). Gather shapes sum over each particle's own
// neighbours (no atomics); the half shell writes each pair's reaction in a
// fixed slab order. Either way the order of every sum depends only on the
// slots, never on the thread count.
//
// The cell list must be reordered (particle k in slot k): windows are slot
// ranges, so slot order is memory order.
#include <stdexcept>
#include <string>

#include "neighbors/shape_half_shell.hpp"
#include "neighbors/shape_team.hpp"
#include "neighbors/shape_windows.hpp"

namespace ksph {

// One pass of `ev` over the active particles in the given shape. HalfShell
// (symmetric evaluators, every particle active) keeps its sums in `scratch`.
template <LoopShape Shape, int Dim, class Space, class Eval>
void for_each_neighbor(const std::string& name, const CellList<Dim, Space>& cells,
                       const CoordView<Dim, Space>& x, const Eval& ev, const ActiveSet<Space>& active,
                       PairScratch<Space>* scratch = nullptr) {
  static_assert(Shape == LoopShape::TeamWindows || is_host_space<Space>,
                "CPU loop shapes run on host spaces only");
  if (active.count == 0) return;
  if (!cells.reordered())
    throw std::logic_error(name + ": the neighbour loop needs particles in cell order (reorder first)");
  const detail::LoopData<Dim, Space, Eval> L(cells, x, ev);
  if constexpr (Shape == LoopShape::TeamWindows) {
    detail::run_team(name, L, ev, active);
  } else if constexpr (Shape == LoopShape::HalfShell) {
    if (active.count != static_cast<int>(cells.size()) || active.list.extent(0) || !scratch)
      throw std::logic_error(name + ": the half shell runs every particle, with a scratch");
    detail::run_half_shell(name, L, ev, active.count, *scratch);
  } else {
    detail::run_host<Shape == LoopShape::CompactList>(name, L, ev, active);
  }
}

// Reference shape for tests and tools: visits every candidate closer than
// `radius` in window order, one particle per thread, with the old scalar pair
// contract (value_type acc; interact(i, j, dx, r2, mirror, acc); finish(i, acc)),
// so a pair may have side effects such as writing a neighbour list.
template <int Dim, class Space, class Pair>
void for_each_candidate(const std::string& name, const CellList<Dim, Space>& cells,
                        const CoordView<Dim, Space>& x, double radius, const Pair& pair) {
  const int n = static_cast<int>(cells.size());
  if (n == 0) return;
  if (!cells.reordered())
    throw std::logic_error(name + ": the neighbour loop needs particles in cell order (reorder first)");
  const CellGrid<Dim> g = cells.grid();
  for (int d = 0; d < Dim; ++d)
    if (g.periodic[d] && radius > 0.5 * g.extent[d])
      throw std::invalid_argument(name + ": radius exceeds half the periodic box");
  const auto offsets = cells.offsets();
  const double R2 = radius * radius;
  Kokkos::parallel_for(
      name, Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
        double xi[Dim];
        for (int d = 0; d < Dim; ++d) xi[d] = x(i, d);
        typename Pair::value_type acc{};
        for_each_window(g, offsets, xi, radius, [&](const Window<Dim>& w) {
          for (int j = w.begin; j < w.end; ++j) {
            double dx[Dim];
            double r2 = 0.0;
            for (int d = 0; d < Dim; ++d) {
              dx[d] = w.shift[d] + w.sign[d] * x(j, d);
              r2 += dx[d] * dx[d];
            }
            if (r2 < R2) pair.interact(i, j, dx, r2, w.mirror, acc);
          }
        });
        pair.finish(i, acc);
      });
}

}  // namespace ksph
