#pragma once
// Loop shapes: how a pass of an evaluator (neighbors/pair_contract.hpp) is laid
// out on the hardware. Every shape runs the same pairs through the same
// evaluator; the shape is a compile-time choice per backend, so a binary holds
// only the loops it runs.
//
//   Windows      (CPU) a thread per particle, each window swept by a vector
//                loop over contiguous slots, rounded up to whole registers
//                and masked (no gathers, no scalar remainder).
//   CompactList  (CPU) a thread per particle; the candidates within R are
//                first compacted into a short list on the stack, then one
//                vector loop runs the pair over the list (gathers, but only
//                real neighbours). The scalar compaction costs what the
//                masked lanes save: on par with Windows for forces (perf/).
//   HalfShell    (CPU, symmetric pairs) each pair once, as SWIFT does: a
//                particle sweeps only the windows ahead of it in slot order
//                and adds the reaction to its neighbours; slabs of cells are
//                coloured so threads never write the same particle, and the
//                order of every particle's sums is fixed by the slabs, not by
//                the threads (results stay bitwise for any thread count).
//   TeamWindows  (GPU) a team per block of particles, a thread per particle,
//                the vector lanes over the slots of each window, joined by a
//                team-vector reduction. Runs on every backend (on CPUs with
//                one lane), which is how the tests check it against brute force.
#include <type_traits>

#include "neighbors/cell_list.hpp"
#include "neighbors/pair_contract.hpp"

namespace ksph {

enum class LoopShape { Windows, CompactList, HalfShell, TeamWindows };

inline const char* loop_shape_name(LoopShape s) {
  switch (s) {
    case LoopShape::Windows:
      return "windows";
    case LoopShape::CompactList:
      return "compact_list";
    case LoopShape::HalfShell:
      return "half_shell";
    default:
      return "team_windows";
  }
}

template <class Space>
inline constexpr bool is_host_space = std::is_same<typename Space::memory_space, Kokkos::HostSpace>::value;

// The shapes of a run's passes: on CPUs the density sweeps windows and the
// force (a symmetric pair) runs each pair once; GPUs use team lanes.
template <class Space>
struct DefaultShapes {
  static constexpr LoopShape density = is_host_space<Space> ? LoopShape::Windows : LoopShape::TeamWindows;
  static constexpr LoopShape force = is_host_space<Space> ? LoopShape::HalfShell : LoopShape::TeamWindows;
};
// Every pass in the GPU shape (on CPUs with one lane: how tests check it on the host).
struct TeamShapes {
  static constexpr LoopShape density = LoopShape::TeamWindows, force = LoopShape::TeamWindows;
};
// The CPU alternatives for the force: every pair from both sides, swept or compacted.
struct WindowForceShapes {
  static constexpr LoopShape density = LoopShape::Windows, force = LoopShape::Windows;
};
struct CompactForceShapes {
  static constexpr LoopShape density = LoopShape::Windows, force = LoopShape::CompactList;
};

namespace detail {

inline constexpr int kMaxSums = 12, kMaxMaxes = 2;

template <class Eval>
struct Counts {
  static constexpr int NS = Eval::n_sum, NM = Eval::n_max, NJ = Eval::n_j;
  static constexpr int NJ1 = NJ > 0 ? NJ : 1, NM1 = NM > 0 ? NM : 1;
  static_assert(NS >= 1 && NS <= kMaxSums && NM <= kMaxMaxes, "evaluator accumulators exceed the loop's");
};

// What every shape reads: the grid, the cells' slot ranges, positions, and
// the evaluator's j values as raw device pointers.
template <int Dim, class Space, class Eval>
struct LoopData {
  CellGrid<Dim> g;
  Kokkos::View<const int*, typename Space::memory_space> offsets;
  CoordView<Dim, Space> x;
  const Coord* xp[Dim];
  const Real* jp[Counts<Eval>::NJ1];

  LoopData(const CellList<Dim, Space>& cells, const CoordView<Dim, Space>& pos, const Eval& ev)
      : g(cells.grid()), offsets(cells.offsets()), x(pos) {
    for (int d = 0; d < Dim; ++d) xp[d] = pos.data() + d * pos.stride(1);
    for (int k = 0; k < Eval::n_j; ++k) jp[k] = ev.j_field(k);
  }
};

}  // namespace detail
}  // namespace ksph
