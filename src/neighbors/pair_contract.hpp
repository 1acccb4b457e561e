#pragma once
// What a physics term gives the neighbour loop (HOOMD-blue's pair evaluators,
// Cabana's neighbor_parallel_for): the loop owns memory access and the loop
// shape, the evaluator owns the arithmetic.
//
//   struct Eval {
//     static constexpr int n_sum;   // accumulators summed over neighbours
//     static constexpr int n_max;   // accumulators reduced by max (0 allowed)
//     static constexpr int n_j;     // values the loop loads for each candidate j
//     struct I { ... };             // i's values, loaded once per particle
//     I load_i(int i) const;
//     double radius(int i, const I&) const;       // search radius of i in this pass
//     const Real* j_field(int k) const;           // where value k of j lives (device pointer)
//     void pair(const I&, const Real (&jv)[n_j], const Real (&dx)[Dim], Real r2, int mirror,
//               Real (&sum)[n_sum], Real (&max)[n_max]) const;
//     void finish(int i, const I&, const PairSums<n_sum, n_max>&) const;
//   };
//
// pair() sees every candidate closer than radius(i), j == i included (r2 == 0),
// with dx = x_i - x_j' for j's image j' (see neighbors/windows.hpp; bit d of
// `mirror`: j' is j's mirror ghost across a wall normal to axis d). It must be
// branch-free arithmetic on its arguments and the evaluator's constants (no
// View access), so a vector loop can run it lane by lane; it writes every
// output, with zero (sums) or lowest() (maxes) for pairs it does not count.
// Per-particle factors belong in a pass before the loop (read as j values),
// not in pair(). Physics choices fixed for a run are template parameters of
// the evaluator, so the compiled loop holds only the run's terms.
//
// Symmetric evaluators (static constexpr bool symmetric = true) also run in
// the half shell (each pair once) and add:
//     void pair_sym(..., Real (&sum)[n_sum], Real (&max)[n_max],
//                   Real (&sum_j)[n_sum], Real (&max_j)[n_max]) const;  // both sides
//     Real* sum_target(int k) const;  // where sum k may accumulate (or nullptr)
//     Real* max_target(int k) const;  // finish() must accept its sums from there
#include <type_traits>

#include "core/types.hpp"

namespace ksph {

template <int NS, int NM>
struct PairSums {
  static constexpr int n_sum = NS, n_max = NM;
  Real sum[NS > 0 ? NS : 1];
  Real max[NM > 0 ? NM : 1];

  KOKKOS_INLINE_FUNCTION void init() {
    for (int k = 0; k < (NS > 0 ? NS : 1); ++k) sum[k] = Real(0);
    for (int k = 0; k < (NM > 0 ? NM : 1); ++k) max[k] = Kokkos::reduction_identity<Real>::max();
  }
  KOKKOS_INLINE_FUNCTION void join(const PairSums& o) {
    for (int k = 0; k < NS; ++k) sum[k] += o.sum[k];
    for (int k = 0; k < NM; ++k) max[k] = max[k] < o.max[k] ? o.max[k] : max[k];
  }
};

// Kokkos reducer over PairSums (team and vector-lane reductions).
template <class Sums>
struct PairSumsReducer {
  using reducer = PairSumsReducer;
  using value_type = Sums;
  using result_view_type = Kokkos::View<value_type, Kokkos::HostSpace, Kokkos::MemoryUnmanaged>;
  value_type* ref;

  KOKKOS_INLINE_FUNCTION explicit PairSumsReducer(value_type& r) : ref(&r) {}
  KOKKOS_INLINE_FUNCTION void join(value_type& dest, const value_type& src) const { dest.join(src); }
#if KOKKOS_VERSION < 40000
  KOKKOS_INLINE_FUNCTION void join(volatile value_type& dest, const volatile value_type& src) const {
    for (int k = 0; k < Sums::n_sum; ++k) dest.sum[k] += src.sum[k];
    for (int k = 0; k < Sums::n_max; ++k) dest.max[k] = dest.max[k] < src.max[k] ? src.max[k] : dest.max[k];
  }
#endif
  KOKKOS_INLINE_FUNCTION void init(value_type& v) const { v.init(); }
  KOKKOS_INLINE_FUNCTION value_type& reference() const { return *ref; }
  KOKKOS_INLINE_FUNCTION result_view_type view() const { return result_view_type(ref); }
  KOKKOS_INLINE_FUNCTION bool references_scalar() const { return true; }
};

template <class Eval>
using SumsOf = PairSums<Eval::n_sum, Eval::n_max>;

// Which particles a pass visits: all of 0..count-1, or the slots in a list.
template <class Space>
struct ActiveSet {
  IndexView<Space> list;  // empty: every particle
  int count = 0;
  KOKKOS_INLINE_FUNCTION int operator()(int k) const { return list.extent(0) ? list(k) : k; }
  static ActiveSet all(int n) {
    ActiveSet a;
    a.count = n;
    return a;
  }
};

}  // namespace ksph
