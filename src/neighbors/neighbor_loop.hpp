#pragma once
// The neighbour loop: one pass of an evaluator (neighbors/pair_contract.hpp)
// over the active particles, gather-style (every particle sums over its own
// neighbours: no atomics, and the summation order depends only on the slots,
// never on the thread count). The loop shape is a choice made per backend;
// every shape runs the same pairs through the same evaluator:
//
//   Windows      (CPU) a thread per particle, each window swept by a vector
//                loop over contiguous slots, rounded up to whole registers
//                and masked (no gathers, no scalar remainder).
//   CompactList  (CPU) a thread per particle; the candidates within R are
//                first compacted into a short list on the stack, then one
//                vector loop runs the pair over the list (gathers, but only
//                real neighbours). The scalar compaction costs what the
//                masked lanes save: on par with Windows for forces (perf/).
//   TeamWindows  (GPU) a team per block of particles, a thread per particle,
//                the vector lanes over the slots of each window, joined by a
//                team-vector reduction. Runs on every backend (on CPUs with
//                one lane), which is how the tests check it against brute force.
//
// The cell list must be reordered (particle k in slot k): windows are slot
// ranges, so slot order is memory order.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "neighbors/cell_list.hpp"
#include "neighbors/pair_contract.hpp"
#include "neighbors/windows.hpp"

// The vector loops name their accumulators, because g++ vectorises a reduction
// over named scalars but not over an array or a struct.
#if defined(KSPH_OMP_SIMD) && !defined(__CUDA_ARCH__) && !defined(__HIP_DEVICE_COMPILE__)
// clang-format off
#define KSPH_SIMD_REDUCE \
  _Pragma("omp simd reduction(+ : s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11) reduction(max : x0, x1)")
// clang-format on
#else
#define KSPH_SIMD_REDUCE
#endif

namespace ksph {

enum class LoopShape { Windows, CompactList, TeamWindows };

inline const char* loop_shape_name(LoopShape s) {
  return s == LoopShape::Windows ? "windows"
                                 : (s == LoopShape::CompactList ? "compact_list" : "team_windows");
}

template <class Space>
inline constexpr bool is_host_space = std::is_same<typename Space::memory_space, Kokkos::HostSpace>::value;

namespace detail {

inline constexpr int kMaxSums = 12, kMaxMaxes = 2;

// Adds lane k's contribution to accumulator s<k> / x<k> when the evaluator has it.
#define KSPH_ADD_SUM(k) \
  if constexpr (NS > k) s##k += m ? cs[k] : Real(0);
#define KSPH_ADD_MAX(k) \
  if constexpr (NM > k) x##k = m && cm[k] > x##k ? cm[k] : x##k;
#define KSPH_ALL_SUMS                                                                             \
  KSPH_ADD_SUM(0)                                                                                 \
  KSPH_ADD_SUM(1)                                                                                 \
  KSPH_ADD_SUM(2)                                                                                 \
  KSPH_ADD_SUM(3) KSPH_ADD_SUM(4) KSPH_ADD_SUM(5) KSPH_ADD_SUM(6) KSPH_ADD_SUM(7) KSPH_ADD_SUM(8) \
      KSPH_ADD_SUM(9) KSPH_ADD_SUM(10) KSPH_ADD_SUM(11) KSPH_ADD_MAX(0) KSPH_ADD_MAX(1)
#define KSPH_DECLARE_ACCUMULATORS                                                                        \
  Real s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0, s8 = 0, s9 = 0, s10 = 0, s11 = 0; \
  Real x0 = Kokkos::reduction_identity<Real>::max(), x1 = x0;
#define KSPH_STORE_ACCUMULATORS(acc)                                                   \
  {                                                                                    \
    const Real t_[kMaxSums] = {s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11};      \
    const Real u_[kMaxMaxes] = {x0, x1};                                               \
    for (int k = 0; k < NS; ++k) acc.sum[k] += t_[k];                                  \
    for (int k = 0; k < NM; ++k) acc.max[k] = acc.max[k] < u_[k] ? u_[k] : acc.max[k]; \
  }

template <class Eval>
struct Counts {
  static constexpr int NS = Eval::n_sum, NM = Eval::n_max, NJ = Eval::n_j;
  static constexpr int NJ1 = NJ > 0 ? NJ : 1, NM1 = NM > 0 ? NM : 1;
  static_assert(NS >= 1 && NS <= kMaxSums && NM <= kMaxMaxes, "evaluator accumulators exceed the loop's");
};

// One window, vectorised: lanes past the window's end read the next slots (the
// Views are padded) and are masked off, so every window is whole registers.
template <int Dim, class Eval>
inline void window_sums(const Eval& ev, const typename Eval::I& iv,
                        const Real* const (&jp)[Counts<Eval>::NJ1], const Coord* const (&xp)[Dim],
                        const Window<Dim>& w, Real R2, SumsOf<Eval>& acc) {
  using C = Counts<Eval>;
  constexpr int NS = C::NS, NM = C::NM, NJ = C::NJ;
  // local copies: g++ only sees loop-invariant bases (and no gathers) in locals
  const Real* lp[C::NJ1];
  for (int k = 0; k < NJ; ++k) lp[k] = jp[k];
  const Coord* lx[Dim];
  double sh[Dim], sg[Dim];
  for (int d = 0; d < Dim; ++d) lx[d] = xp[d], sh[d] = w.shift[d], sg[d] = w.sign[d];
  const int mirror = w.mirror;
  // 64-bit indices: with an int index g++ picks 16 lanes (two registers per double) and spills
  const std::int64_t b = w.begin, e = w.end, ee = b + (e - b + kSimdWidth - 1) / kSimdWidth * kSimdWidth;
  const typename Eval::I ivl = iv;  // a local copy: loads from a reference can block vectorisation
  KSPH_DECLARE_ACCUMULATORS
  KSPH_SIMD_REDUCE
  for (std::int64_t j = b; j < ee; ++j) {
    Real dx[Dim];
    Real r2 = 0;
    for (int d = 0; d < Dim; ++d) {
      dx[d] = static_cast<Real>(sh[d] + sg[d] * lx[d][j]);
      r2 += dx[d] * dx[d];
    }
    const bool m = (j < e) & (r2 < R2);
    Real jv[C::NJ1];
    for (int k = 0; k < NJ; ++k) jv[k] = lp[k][j];
    Real cs[NS], cm[C::NM1];
    ev.pair(ivl, jv, dx, r2, mirror, cs, cm);
    KSPH_ALL_SUMS
  }
  KSPH_STORE_ACCUMULATORS(acc)
}

// Candidates within R, compacted: slot, separation and mirror bits per entry.
template <int Dim>
struct CompactBuffer {
  static constexpr int capacity = 512;
  int n = 0;
  std::int64_t slot[capacity + kSimdWidth];  // 64-bit lanes, as in window_sums
  std::int64_t mirror[capacity + kSimdWidth];
  Real dx[Dim][capacity + kSimdWidth];
};

template <int Dim, class Eval>
inline void list_sums(const Eval& ev, const typename Eval::I& iv, const Real* const (&jp)[Counts<Eval>::NJ1],
                      CompactBuffer<Dim>& buf, SumsOf<Eval>& acc) {
  using C = Counts<Eval>;
  constexpr int NS = C::NS, NM = C::NM, NJ = C::NJ;
  const std::int64_t n = buf.n, nn = (n + kSimdWidth - 1) / kSimdWidth * kSimdWidth;
  for (std::int64_t t = n; t < nn; ++t) {  // padding lanes: a valid slot, masked off
    buf.slot[t] = buf.slot[0], buf.mirror[t] = 0;
    for (int d = 0; d < Dim; ++d) buf.dx[d][t] = Real(0);
  }
  const Real* lp[C::NJ1];
  for (int k = 0; k < NJ; ++k) lp[k] = jp[k];
  const std::int64_t* slots = buf.slot;
  const std::int64_t* mirrors = buf.mirror;
  const Real* dxs[Dim];
  for (int d = 0; d < Dim; ++d) dxs[d] = buf.dx[d];
  const typename Eval::I ivl = iv;
  KSPH_DECLARE_ACCUMULATORS
  KSPH_SIMD_REDUCE
  for (std::int64_t t = 0; t < nn; ++t) {
    const std::int64_t j = slots[t];
    Real dx[Dim];
    Real r2 = 0;
    for (int d = 0; d < Dim; ++d) {
      dx[d] = dxs[d][t];
      r2 += dx[d] * dx[d];
    }
    const bool m = t < n;
    Real jv[C::NJ1];
    for (int k = 0; k < NJ; ++k) jv[k] = lp[k][j];
    Real cs[NS], cm[C::NM1];
    ev.pair(ivl, jv, dx, r2, static_cast<int>(mirrors[t]), cs, cm);
    KSPH_ALL_SUMS
  }
  KSPH_STORE_ACCUMULATORS(acc)
  buf.n = 0;
}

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

// Host shapes: plain host lambdas (their stack buffers never reach a device compiler).
template <bool Compact, int Dim, class Space, class Eval>
void run_host(const std::string& name, const LoopData<Dim, Space, Eval>& L, const Eval& ev,
              const ActiveSet<Space>& active) {
  using Policy = Kokkos::RangePolicy<Space, Kokkos::Schedule<Kokkos::Dynamic>>;
  Kokkos::parallel_for(name, Policy(0, active.count, Kokkos::ChunkSize(16)), [=](int k) {
    const int i = active(k);
    const auto iv = ev.load_i(i);
    double xi[Dim];
    for (int d = 0; d < Dim; ++d) xi[d] = L.x(i, d);
    const double R = ev.radius(i, iv);
    const Real R2 = static_cast<Real>(R * R);
    SumsOf<Eval> acc;
    acc.init();
    if constexpr (!Compact) {
      for_each_window(L.g, L.offsets, xi, R,
                      [&](const Window<Dim>& w) { window_sums<Dim>(ev, iv, L.jp, L.xp, w, R2, acc); });
    } else {
      CompactBuffer<Dim> buf;
      for_each_window(L.g, L.offsets, xi, R, [&](const Window<Dim>& w) {
        for (int s = w.begin; s < w.end; ++s) {
          Real r2 = 0;
          const int n = buf.n;
          for (int d = 0; d < Dim; ++d) {
            const Real dx = static_cast<Real>(w.shift[d] + w.sign[d] * L.xp[d][s]);
            buf.dx[d][n] = dx;
            r2 += dx * dx;
          }
          buf.slot[n] = s;
          buf.mirror[n] = w.mirror;
          buf.n = n + (r2 < R2);
          if (buf.n == CompactBuffer<Dim>::capacity) list_sums<Dim>(ev, iv, L.jp, buf, acc);
        }
      });
      if (buf.n > 0) list_sums<Dim>(ev, iv, L.jp, buf, acc);
    }
    ev.finish(i, iv, acc);
  });
}

template <class Space>
struct TeamShape {
  static constexpr int vector = is_host_space<Space> ? 1 : 16;  // lanes per particle
  static constexpr int team = is_host_space<Space> ? 1 : 8;     // particles per team
};

template <int Dim, class Space, class Eval>
void run_team(const std::string& name, const LoopData<Dim, Space, Eval>& L, const Eval& ev,
              const ActiveSet<Space>& active) {
  using Policy = Kokkos::TeamPolicy<Space>;
  using Member = typename Policy::member_type;
  using Sums = SumsOf<Eval>;
  using C = Counts<Eval>;
  constexpr int T = TeamShape<Space>::team, V = TeamShape<Space>::vector;
  const int league = (active.count + T - 1) / T;
  Kokkos::parallel_for(
      name, Policy(league, T, V), KOKKOS_LAMBDA(const Member& team) {
        Kokkos::parallel_for(Kokkos::TeamThreadRange(team, T), [&](int t) {
          const int k = team.league_rank() * T + t;
          if (k >= active.count) return;
          const int i = active(k);
          const auto iv = ev.load_i(i);
          double xi[Dim];
          for (int d = 0; d < Dim; ++d) xi[d] = L.x(i, d);
          const double R = ev.radius(i, iv);
          const Real R2 = static_cast<Real>(R * R);
          Sums acc;
          acc.init();
          for_each_window(L.g, L.offsets, xi, R, [&](const Window<Dim>& w) {
            Sums part;
            Kokkos::parallel_reduce(
                Kokkos::ThreadVectorRange(team, w.begin, w.end),
                [&](int j, Sums& a) {
                  Real dx[Dim];
                  Real r2 = 0;
                  for (int d = 0; d < Dim; ++d) {
                    dx[d] = static_cast<Real>(w.shift[d] + w.sign[d] * L.xp[d][j]);
                    r2 += dx[d] * dx[d];
                  }
                  if (!(r2 < R2)) return;
                  Real jv[C::NJ1];
                  for (int q = 0; q < C::NJ; ++q) jv[q] = L.jp[q][j];
                  Real cs[C::NS > 0 ? C::NS : 1], cm[C::NM1];
                  ev.pair(iv, jv, dx, r2, w.mirror, cs, cm);
                  for (int q = 0; q < C::NS; ++q) a.sum[q] += cs[q];
                  for (int q = 0; q < C::NM; ++q) a.max[q] = a.max[q] < cm[q] ? cm[q] : a.max[q];
                },
                PairSumsReducer<Sums>(part));
            acc.join(part);
          });
          Kokkos::single(Kokkos::PerThread(team), [&]() { ev.finish(i, iv, acc); });
        });
      });
}

}  // namespace detail

// The shapes a run's passes use, fixed at compile time so a binary holds only
// the loops it runs: CPUs sweep windows, GPUs use team lanes.
template <class Space>
struct DefaultShapes {
  static constexpr LoopShape density = is_host_space<Space> ? LoopShape::Windows : LoopShape::TeamWindows;
  static constexpr LoopShape force = is_host_space<Space> ? LoopShape::Windows : LoopShape::TeamWindows;
};
// Every pass in the GPU shape (on CPUs with one lane: how tests check it on the host).
struct TeamShapes {
  static constexpr LoopShape density = LoopShape::TeamWindows, force = LoopShape::TeamWindows;
};
// Forces through a compacted list (the CPU alternative).
struct CompactForceShapes {
  static constexpr LoopShape density = LoopShape::Windows, force = LoopShape::CompactList;
};

// One pass of `ev` over the active particles in the given shape.
template <LoopShape Shape, int Dim, class Space, class Eval>
void for_each_neighbor(const std::string& name, const CellList<Dim, Space>& cells,
                       const CoordView<Dim, Space>& x, const Eval& ev, const ActiveSet<Space>& active) {
  static_assert(Shape == LoopShape::TeamWindows || is_host_space<Space>,
                "CPU loop shapes run on host spaces only");
  if (active.count == 0) return;
  if (!cells.reordered())
    throw std::logic_error(name + ": the neighbour loop needs particles in cell order (reorder first)");
  const detail::LoopData<Dim, Space, Eval> L(cells, x, ev);
  if constexpr (Shape == LoopShape::TeamWindows)
    detail::run_team(name, L, ev, active);
  else
    detail::run_host<Shape == LoopShape::CompactList>(name, L, ev, active);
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
