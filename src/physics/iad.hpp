#pragma once
// Integral approach to derivatives (IAD; Garcia-Senz, Cabezon & Escartin 2012,
// as SPH-EXA uses): grad_i W_ij is replaced by C_i (x_j - x_i) W_ij(h_i) with
// C_i the inverse of tau_i = sum_j (m_j/rho_j) (x_j - x_i)(x_j - x_i)^T W_ij(h_i),
// which makes gradients of linear fields exact on any particle distribution.
// The Dim x Dim inverses come from Kokkos-Kernels' batched serial LU.
#include <KokkosBatched_LU_Decl.hpp>
#include <KokkosBatched_LU_Serial_Impl.hpp>
#include <KokkosBatched_SolveLU_Decl.hpp>

#include "neighbors/neighbor_loop.hpp"
#include "physics/fluid_views.hpp"

namespace ksph {

template <int Dim, class Space>
using TensorView = Kokkos::View<Real * [Dim * Dim], Kokkos::LayoutLeft, typename Space::memory_space>;

// Inverts a small row-major matrix with KokkosBatched SerialLU + SerialSolveLU
// (in double: tau is summed in Real, inverted once per particle). Returns
// false when the matrix is singular.
template <int Dim>
KOKKOS_INLINE_FUNCTION bool invert_small(double (&a)[Dim * Dim], double (&inv)[Dim * Dim]) {
  using Unmanaged = Kokkos::View<double**, Kokkos::LayoutRight, Kokkos::AnonymousSpace,
                                 Kokkos::MemoryTraits<Kokkos::Unmanaged>>;
  double scale = 0.0;
  for (int k = 0; k < Dim * Dim; ++k) scale = math::max(scale, math::fabs(a[k]));
  if (!(scale > 0.0)) return false;
  for (int k = 0; k < Dim * Dim; ++k) a[k] /= scale;
  for (int r = 0; r < Dim; ++r)
    for (int c = 0; c < Dim; ++c) inv[r * Dim + c] = r == c ? 1.0 : 0.0;
  Unmanaged A(a, Dim, Dim), B(inv, Dim, Dim);
  KokkosBatched::SerialLU<KokkosBatched::Algo::LU::Unblocked>::invoke(A);
  for (int r = 0; r < Dim; ++r)
    if (!(math::fabs(A(r, r)) > 1e-12)) return false;
  KokkosBatched::SerialSolveLU<KokkosBatched::Trans::NoTranspose,
                               KokkosBatched::Algo::SolveLU::Unblocked>::invoke(A, B);
  for (int k = 0; k < Dim * Dim; ++k) inv[k] /= scale;
  return true;
}

// The IAD matrices of a run: C_i and a weight that is 1 where tau_i was
// invertible and 0 where the particle falls back to the kernel gradient.
template <int Dim, class Space>
struct IadMatrices {
  TensorView<Dim, Space> C;
  ScalarView<Space> ok;
};

template <int Dim, class Space, class K>
struct IadEval {
  static constexpr int n_sum = Dim * Dim, n_max = 0, n_j = 2;  // j: m, rho
  struct I {
    Real h, inv_h;
  };
  FluidViews<Dim, Space> f;
  IadMatrices<Dim, Space> out;

  KOKKOS_INLINE_FUNCTION I load_i(int i) const { return I{f.h(i), Real(1) / f.h(i)}; }
  KOKKOS_INLINE_FUNCTION double radius(int, const I& iv) const {
    return K::radius * static_cast<double>(iv.h);
  }
  const Real* j_field(int k) const { return k == 0 ? f.m.data() : f.rho.data(); }
  KOKKOS_FORCEINLINE_FUNCTION void pair(const I& iv, const Real (&jv)[n_j], const Real (&dx)[Dim], Real r2,
                                        int, Real (&sum)[n_sum], Real (&)[1]) const {
    // the product with dx dx^T vanishes at r = 0 and W beyond the support
    const Real w = jv[0] / jv[1] * K::w(math::sqrt(r2) * iv.inv_h, iv.inv_h);
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) sum[a * Dim + b] = w * dx[a] * dx[b];
  }
  KOKKOS_INLINE_FUNCTION void finish(int i, const I&, const SumsOf<IadEval>& acc) const {
    double a[Dim * Dim], inv[Dim * Dim];
    for (int k = 0; k < Dim * Dim; ++k) a[k] = acc.sum[k];
    const bool ok = invert_small<Dim>(a, inv);
    out.ok(i) = ok ? Real(1) : Real(0);
    for (int k = 0; k < Dim * Dim; ++k) out.C(i, k) = ok ? static_cast<Real>(inv[k]) : Real(0);
  }
};

// C_i for every particle; returns how many tau_i were singular (those
// particles fall back to the kernel gradient).
template <int Dim, class Space, class K, LoopShape Shape = DefaultShapes<Space>::density>
int compute_iad(const ParticleSet<Dim, Space>& ps, const CellList<Dim, Space>& cells,
                IadMatrices<Dim, Space>& m) {
  const std::size_t n = ps.size();
  if (m.C.extent(0) < padded(n)) {
    m.C = TensorView<Dim, Space>("ksph::iad::C", padded(n));
    m.ok = ScalarView<Space>("ksph::iad::ok", padded(n));
  }
  for_each_neighbor<Shape>("ksph::iad", cells, ps.position(),
                           IadEval<Dim, Space, K>{FluidViews<Dim, Space>::from(ps), m},
                           ActiveSet<Space>::all(static_cast<int>(n)));
  int bad = 0;
  auto ok = m.ok;
  Kokkos::parallel_reduce(
      "ksph::iad::count", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, int& c) { c += ok(i) == Real(0); }, bad);
  return bad;
}

}  // namespace ksph
