#pragma once
// The CPU shape HalfShell (neighbors/loop_shape.hpp): each pair once.
//
// A pair (i, j') with j' an image of j counts from i when j' lies ahead of i
// in the order of (image cell along the slowest axis, ..., along x, slot);
// the order is translation invariant, so exactly one of (i, j') and (j, i')
// is ahead. i sweeps only those windows (its own row from slot i + 1), sums
// its side and adds j's side into scratch sums. Mirror ghosts are not pairs of
// two particles (j sees its own ghost of i): their windows are swept
// gather-style for i alone.
//
// Threads: the slowest axis is cut into K slabs at least one search radius
// thick, so the pairs of slab s write only slabs s and s + 1 (mod K on a
// periodic axis; K is even there). Even slabs run first, odd slabs after,
// each slab's particles in slot order: no two threads write one particle, and
// every particle receives its sums in the same order for any thread count.
// With fewer than kMinSlabs slabs the pass runs gather-style (Windows).
// On several ranks a ghost sweeps only the windows that hold an owned particle.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "neighbors/shape_windows.hpp"

namespace ksph {

// Per-particle sums the half shell accumulates between its slabs, for the sums
// an evaluator has no place of its own for (its sum_target() is null).
template <class Space>
struct PairScratch {
  Kokkos::View<Real**, Kokkos::LayoutLeft, typename Space::memory_space> sums;
  int slabs = 0;  // slabs of the last pass; 0: it ran gather-style (too few slabs)
  // >= 0: the slab count the caller already worked out from the same radii
  // (half_shell_slabs), used by the next pass instead of its own maximum (one
  // reduction, and on several ranks one message, less); the pass resets it.
  int planned_slabs = -1;
  // The largest radius over every rank (several MPI ranks): the slabs, and so
  // each particle's order of sums, must not depend on which particles a rank holds.
  double (*global_max)(double) = nullptr;
  // Several ranks: owned_before(s), the owned particles in slots 0..s-1 (n + 1
  // entries). A ghost's windows holding no owned particle are skipped: the
  // pairs of two ghosts change no owned particle's sums (empty: all owned).
  IndexView<Space> owned_before;
  void reserve(std::size_t n, int columns) {
    if (sums.extent(0) < padded(n) || static_cast<int>(sums.extent(1)) < columns)
      sums = decltype(sums)(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::pair_scratch"), padded(n),
                            columns);
  }
};

namespace detail {

inline constexpr int kMinSlabs = 4;

// The slabs of a half shell whose largest search radius is R_max (0: too few,
// the pass runs gather-style).
template <int Dim>
int half_shell_slabs(const CellGrid<Dim>& g, double R_max) {
  constexpr int a = Dim - 1;  // slabs along the slowest axis
  const double cell = g.extent[a] / g.n[a];
  const int thick = std::max(1, static_cast<int>(std::ceil(R_max / cell * (1.0 + 1e-12))));
  int K = g.n[a] / thick;
  if (g.periodic[a] && K % 2) --K;
  return K < kMinSlabs ? 0 : K;  // a fixed rule, so the shape never depends on the thread count
}

// The first slot of (non-mirror) window w that the half shell pairs with
// particle i in cell ci: the window's images ahead of i in the order of (image
// cell along the slowest axis, ..., along x, slot); w.end when none is.
template <int Dim>
inline int half_shell_begin(const int (&ci)[Dim], int i, const CellGrid<Dim>& g, const Window<Dim>& w) {
  int order = 0;  // +1: the window's images lie ahead of i, -1: behind, 0: i's own row
  for (int d = Dim - 1; d >= 1 && order == 0; --d) {
    const int img = w.cell[d] + w.wrap[d] * g.n[d];
    order = img > ci[d] ? 1 : (img < ci[d] ? -1 : 0);
  }
  if (order == 0) order = w.wrap[0] > 0 ? 1 : (w.wrap[0] < 0 ? -1 : 0);
  if (order < 0) return w.end;
  return order > 0 ? w.begin : std::max(w.begin, i + 1);
}

// A gather over what the half shell sweeps from each particle: every mirror
// window, and of the others the slots ahead of it (half_shell_begin). A pass
// whose result only the half shell reads (the force's search radius) needs no
// more than that. (neighbors/far_reach.hpp walks cells instead; the tests check
// its walk against this sweep.)
template <int Dim, class Space, class Eval>
void run_host_ahead(const std::string& name, const LoopData<Dim, Space, Eval>& L, const Eval& ev, int n) {
  using Policy = Kokkos::RangePolicy<Space, Kokkos::Schedule<Kokkos::Dynamic>>;
  Kokkos::parallel_for(name, Policy(0, n, Kokkos::ChunkSize(16)), [=](int i) {
    const auto iv = ev.load_i(i);
    double xi[Dim];
    int ci[Dim];
    for (int d = 0; d < Dim; ++d) xi[d] = L.x(i, d), ci[d] = L.g.coord(xi[d], d);
    const double R = ev.radius(i, iv);
    const Real R2 = static_cast<Real>(R * R);
    SumsOf<Eval> acc;
    acc.init();
    for_each_window(L.g, L.offsets, xi, R, [&](const Window<Dim>& w) {
      if (w.mirror) return window_sums<Dim>(ev, iv, L.jp, L.xp, w, R2, acc);
      Window<Dim> ahead = w;
      ahead.begin = half_shell_begin(ci, i, L.g, w);
      if (ahead.begin < ahead.end) window_sums<Dim>(ev, iv, L.jp, L.xp, ahead, R2, acc);
    });
    ev.finish(i, iv, acc);
  });
}

// One window ahead of i, from slot `begin`: i's sums as in window_sums, j's
// added into the sums `out`. Lanes past the window's end add zero, so they
// store the value they loaded: the caller points `out` at a private copy
// where those slots may belong to another thread. (No masked store: a load
// after one cannot take the stored value directly, ~1.5x slower, and g++
// contracts multiply-adds differently in a masked loop, so a window would
// round differently depending on what follows it in memory.)
template <int Dim, class Eval>
inline void window_sums_sym(const Eval& ev, const typename Eval::I& iv,
                            const Real* const (&jp)[Counts<Eval>::NJ1], const Coord* const (&xp)[Dim],
                            const Window<Dim>& w, int begin, Real R2, SumsOf<Eval>& acc,
                            Real* const (&out)[Counts<Eval>::NS + Counts<Eval>::NM1]) {
  using C = Counts<Eval>;
  constexpr int NS = C::NS, NM = C::NM, NJ = C::NJ;
  const Real* lp[C::NJ1];
  for (int k = 0; k < NJ; ++k) lp[k] = jp[k];
  // named pointers, as the accumulators: g++ vectorises no loop over an array of them
  constexpr int NC = NS + C::NM1;
  Real *o0 = out[0], *o1 = out[1 % NC], *o2 = out[2 % NC], *o3 = out[3 % NC], *o4 = out[4 % NC],
       *o5 = out[5 % NC], *o6 = out[6 % NC], *o7 = out[7 % NC], *o8 = out[8 % NC], *o9 = out[9 % NC],
       *o10 = out[10 % NC], *o11 = out[11 % NC];
  Real *q0 = out[NS % NC], *q1 = out[(NS + 1) % NC];
  const Coord* lx[Dim];
  double sh[Dim], sg[Dim];
  for (int d = 0; d < Dim; ++d) lx[d] = xp[d], sh[d] = w.shift[d], sg[d] = w.sign[d];
  const int mirror = w.mirror;
  const LaneIndex b = begin, e = w.end, ee = b + (e - b + kSimdWidth - 1) / kSimdWidth * kSimdWidth;
  const typename Eval::I ivl = iv;
  KSPH_DECLARE_ACCUMULATORS
  KSPH_SIMD_REDUCE
  for (LaneIndex j = b; j < ee; ++j) {
    Real dx[Dim];
    Real r2 = 0;
    for (int d = 0; d < Dim; ++d) {
      dx[d] = static_cast<Real>(sh[d] + sg[d] * lx[d][j]);
      r2 += dx[d] * dx[d];
    }
    const bool live = j < e;
    const bool m = live & (r2 < R2);
    Real jv[C::NJ1];
    KSPH_UNROLL_J
    for (int k = 0; k < NJ; ++k) jv[k] = lp[k][j];
    Real cs[NS], cm[C::NM1], cj[NS], cmj[C::NM1];
    ev.pair_sym(ivl, jv, dx, r2, mirror, cs, cm, cj, cmj);
    KSPH_ALL_SUMS
// clang-format off
#define KSPH_SCATTER_SUM(k) if constexpr (NS > k) o##k[j] += m ? cj[k] : Real(0);
#define KSPH_SCATTER_MAX(k) if constexpr (NM > k) q##k[j] = m && cmj[k] > q##k[j] ? cmj[k] : q##k[j];
    KSPH_SCATTER_SUM(0) KSPH_SCATTER_SUM(1) KSPH_SCATTER_SUM(2) KSPH_SCATTER_SUM(3) KSPH_SCATTER_SUM(4)
    KSPH_SCATTER_SUM(5) KSPH_SCATTER_SUM(6) KSPH_SCATTER_SUM(7) KSPH_SCATTER_SUM(8) KSPH_SCATTER_SUM(9)
    KSPH_SCATTER_SUM(10) KSPH_SCATTER_SUM(11) KSPH_SCATTER_MAX(0) KSPH_SCATTER_MAX(1)
    // clang-format on
#undef KSPH_SCATTER_SUM
#undef KSPH_SCATTER_MAX
  }
  KSPH_STORE_ACCUMULATORS(acc)
}

template <int Dim, class Space, class Eval>
void run_half_shell(const std::string& name, const LoopData<Dim, Space, Eval>& L, const Eval& ev, int n,
                    PairScratch<Space>& scratch) {
  static_assert(Eval::symmetric, "the half shell needs an evaluator with pair_sym()");
  using C = Counts<Eval>;
  constexpr int NS = C::NS, NM = C::NM, NCOL = NS + C::NM1;
  const CellGrid<Dim> g = L.g;
  constexpr int a = Dim - 1;  // slabs along the slowest axis
  // slabs at least one search radius thick
  int K = scratch.planned_slabs;
  scratch.planned_slabs = -1;
  if (K < 0) {
    double R_max = 0.0;
    Kokkos::parallel_reduce(
        name + "::radius", Kokkos::RangePolicy<Space>(0, n),
        [=](int i, double& m) { m = std::max(m, ev.radius(i, ev.load_i(i))); }, Kokkos::Max<double>(R_max));
    if (scratch.global_max) R_max = scratch.global_max(R_max);
    K = half_shell_slabs(g, R_max);
  }
  if (K == 0) {
    scratch.slabs = 0;
    run_host<false>(name, L, ev, ActiveSet<Space>::all(n));
    return;
  }
  scratch.slabs = K;
  // the sums accumulate where the evaluator finishes them (sum_target / max_target),
  // in scratch columns where it has no such place
  Real* out[NCOL];
  for (int k = 0; k < NCOL; ++k)
    out[k] = k < NS ? ev.sum_target(k) : (k - NS < NM ? ev.max_target(k - NS) : nullptr);
  bool need_scratch = false;
  for (int k = 0; k < NS + NM; ++k) need_scratch = need_scratch || !out[k];
  if (need_scratch) {
    scratch.reserve(n, NCOL);
    for (int k = 0; k < NS + NM; ++k)
      if (!out[k]) out[k] = scratch.sums.data() + k * scratch.sums.stride(1);
  }
  Kokkos::parallel_for(name + "::zero", Kokkos::RangePolicy<Space>(0, n), [=](int i) {
    for (int k = 0; k < NS; ++k) out[k][i] = Real(0);
    for (int k = NS; k < NS + NM; ++k) out[k][i] = Kokkos::reduction_identity<Real>::max();
  });
  int stride = 1;  // cells per step along the slab axis
  for (int d = 0; d < a; ++d) stride *= g.n[d];
  const auto offsets = L.offsets;
  const auto ob = scratch.owned_before;
  const bool skip_ghosts = ob.extent(0) > 0;
  for (int colour = 0; colour < 2; ++colour) {
    using Policy = Kokkos::RangePolicy<Space, Kokkos::Schedule<Kokkos::Dynamic>>;
    Kokkos::parallel_for(name, Policy(0, (K - colour + 1) / 2, Kokkos::ChunkSize(1)), [=](int t) {
      const int s = 2 * t + colour;
      auto slab_begin = [&](int q) {
        return offsets(static_cast<int>(static_cast<long>(q) * g.n[a] / K) * stride);
      };
      const int first = slab_begin(s), last = slab_begin(s + 1);
      // the slots this slab's pairs may write: its own and the next slab's (slab 0 after the last)
      const int pad = static_cast<int>(kViewPad);
      const int hi1 = s + 2 <= K ? slab_begin(s + 2) : last, lo2 = s + 2 <= K ? hi1 : slab_begin(0),
                hi2 = s + 2 <= K ? hi1 : slab_begin(1);
      auto safe = [&](int b, int e) {
        const int ee = b + (e - b + kSimdWidth - 1) / kSimdWidth * kSimdWidth;
        const int top1 = hi1 == n ? n + pad : hi1, top2 = hi2 == n ? n + pad : hi2;
        return (b >= first && ee <= top1) || (b >= lo2 && ee <= top2);
      };
      std::vector<Real> bounce;  // an unsafe window's sums (below)
      for (int i = first; i < last; ++i) {
        const auto iv = ev.load_i(i);
        double xi[Dim];
        int ci[Dim];
        for (int d = 0; d < Dim; ++d) xi[d] = L.x(i, d), ci[d] = g.coord(xi[d], d);
        const double R = ev.radius(i, iv);
        const Real R2 = static_cast<Real>(R * R);
        SumsOf<Eval> acc;
        acc.init();
        const bool ghost_i = skip_ghosts && ob(i + 1) == ob(i);
        for_each_window(g, offsets, xi, R, [&](const Window<Dim>& w) {
          if (w.mirror) {
            if (!ghost_i) window_sums<Dim>(ev, iv, L.jp, L.xp, w, R2, acc);
            return;
          }
          const int begin = half_shell_begin(ci, i, g, w);
          if (begin >= w.end || (ghost_i && ob(w.end) == ob(begin))) return;
          if (safe(begin, w.end)) {
            window_sums_sym<Dim>(ev, iv, L.jp, L.xp, w, begin, R2, acc, out);
            return;
          }
          // The padding lanes would store into slots another thread may be
          // writing: the same loop, so the same rounding, on a copy of the
          // window's sums (whether a window needs it depends on the slots
          // after it, so on which ghosts a rank holds; its result must not).
          const int len = w.end - begin, span = len + kSimdWidth;
          bounce.resize(static_cast<std::size_t>(NCOL) * span);
          Real* copy[NCOL];
          for (int k = 0; k < NCOL; ++k) {
            copy[k] = nullptr;
            if (!out[k]) continue;
            Real* c = bounce.data() + static_cast<std::size_t>(k) * span;
            std::copy(out[k] + begin, out[k] + w.end, c);
            std::fill(c + len, c + span, Real(0));
            copy[k] = c - begin;  // indexed by slot, as out[k]
          }
          window_sums_sym<Dim>(ev, iv, L.jp, L.xp, w, begin, R2, acc, copy);
          for (int k = 0; k < NCOL; ++k)
            if (out[k]) std::copy(copy[k] + begin, copy[k] + w.end, out[k] + begin);
        });
        for (int k = 0; k < NS; ++k) out[k][i] += acc.sum[k];
        for (int k = 0; k < NM; ++k) out[NS + k][i] = std::max(out[NS + k][i], acc.max[k]);
      }
    });
  }
  Kokkos::parallel_for(name + "::finish", Kokkos::RangePolicy<Space>(0, n), [=](int i) {
    SumsOf<Eval> acc;
    for (int k = 0; k < NS; ++k) acc.sum[k] = out[k][i];
    for (int k = 0; k < NM; ++k) acc.max[k] = out[NS + k][i];
    ev.finish(i, ev.load_i(i), acc);
  });
}

}  // namespace detail
}  // namespace ksph
