#pragma once
// The CPU shapes Windows and CompactList (neighbors/loop_shape.hpp): a thread
// per particle, vector loops over its windows or its compacted neighbours.
#include <cstdint>
#include <string>

#include "neighbors/loop_shape.hpp"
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
// The loop loading a candidate's j values must unroll completely, or the vector
// loop holds an inner loop and g++ does not vectorise it at all: g++ peels at
// most 16 iterations by itself, and 2D IAD with conductivity loads 18 values
// (that pass ran scalar, at about half the speed, until this was found).
#if defined(__GNUC__) && !defined(__NVCC__) && !defined(__CUDA_ARCH__)
#define KSPH_UNROLL_J _Pragma("GCC unroll 32")
#else
#define KSPH_UNROLL_J
#endif

namespace ksph {
namespace detail {

// Adds lane k's contribution to accumulator s<k> / x<k> when the evaluator has it.
// clang-format off
#define KSPH_ADD_SUM(k) if constexpr (NS > k) s##k += m ? cs[k] : Real(0);
#define KSPH_ADD_MAX(k) if constexpr (NM > k) x##k = m && cm[k] > x##k ? cm[k] : x##k;
#define KSPH_ALL_SUMS                                                                          \
  KSPH_ADD_SUM(0) KSPH_ADD_SUM(1) KSPH_ADD_SUM(2) KSPH_ADD_SUM(3) KSPH_ADD_SUM(4)             \
  KSPH_ADD_SUM(5) KSPH_ADD_SUM(6) KSPH_ADD_SUM(7) KSPH_ADD_SUM(8) KSPH_ADD_SUM(9)             \
  KSPH_ADD_SUM(10) KSPH_ADD_SUM(11) KSPH_ADD_MAX(0) KSPH_ADD_MAX(1)
#define KSPH_DECLARE_ACCUMULATORS                                                              \
  Real s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0, s8 = 0, s9 = 0,        \
       s10 = 0, s11 = 0;                                                                       \
  Real x0 = Kokkos::reduction_identity<Real>::max(), x1 = x0;
#define KSPH_STORE_ACCUMULATORS(acc)                                                           \
  {                                                                                            \
    const Real t_[kMaxSums] = {s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11};              \
    const Real u_[kMaxMaxes] = {x0, x1};                                                       \
    for (int k = 0; k < NS; ++k) acc.sum[k] += t_[k];                                          \
    for (int k = 0; k < NM; ++k) acc.max[k] = acc.max[k] < u_[k] ? u_[k] : acc.max[k];         \
  }
// clang-format on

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
  const LaneIndex b = w.begin, e = w.end, ee = b + (e - b + kSimdWidth - 1) / kSimdWidth * kSimdWidth;
  const typename Eval::I ivl = iv;  // a local copy: loads from a reference can block vectorisation
  KSPH_DECLARE_ACCUMULATORS
  KSPH_SIMD_REDUCE
  for (LaneIndex j = b; j < ee; ++j) {
    Real dx[Dim];
    Real r2 = 0;
    for (int d = 0; d < Dim; ++d) {
      dx[d] = static_cast<Real>(sh[d] + sg[d] * lx[d][j]);
      r2 += dx[d] * dx[d];
    }
    const bool m = (j < e) & (r2 < R2);
    Real jv[C::NJ1];
    KSPH_UNROLL_J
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
  LaneIndex slot[capacity + kSimdWidth];  // lane-wide integers, as in window_sums
  LaneIndex mirror[capacity + kSimdWidth];
  Real dx[Dim][capacity + kSimdWidth];
};

template <int Dim, class Eval>
inline void list_sums(const Eval& ev, const typename Eval::I& iv, const Real* const (&jp)[Counts<Eval>::NJ1],
                      CompactBuffer<Dim>& buf, SumsOf<Eval>& acc) {
  using C = Counts<Eval>;
  constexpr int NS = C::NS, NM = C::NM, NJ = C::NJ;
  const LaneIndex n = buf.n, nn = (n + kSimdWidth - 1) / kSimdWidth * kSimdWidth;
  for (LaneIndex t = n; t < nn; ++t) {  // padding lanes: a valid slot, masked off
    buf.slot[t] = buf.slot[0], buf.mirror[t] = 0;
    for (int d = 0; d < Dim; ++d) buf.dx[d][t] = Real(0);
  }
  const Real* lp[C::NJ1];
  for (int k = 0; k < NJ; ++k) lp[k] = jp[k];
  const LaneIndex* slots = buf.slot;
  const LaneIndex* mirrors = buf.mirror;
  const Real* dxs[Dim];
  for (int d = 0; d < Dim; ++d) dxs[d] = buf.dx[d];
  const typename Eval::I ivl = iv;
  KSPH_DECLARE_ACCUMULATORS
  KSPH_SIMD_REDUCE
  for (LaneIndex t = 0; t < nn; ++t) {
    const LaneIndex j = slots[t];
    Real dx[Dim];
    Real r2 = 0;
    for (int d = 0; d < Dim; ++d) {
      dx[d] = dxs[d][t];
      r2 += dx[d] * dx[d];
    }
    const bool m = t < n;
    Real jv[C::NJ1];
    KSPH_UNROLL_J
    for (int k = 0; k < NJ; ++k) jv[k] = lp[k][j];
    Real cs[NS], cm[C::NM1];
    ev.pair(ivl, jv, dx, r2, static_cast<int>(mirrors[t]), cs, cm);
    KSPH_ALL_SUMS
  }
  KSPH_STORE_ACCUMULATORS(acc)
  buf.n = 0;
}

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

}  // namespace detail
}  // namespace ksph
