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
using TensorView = Kokkos::View<double * [Dim * Dim], Kokkos::LayoutLeft, typename Space::memory_space>;

template <int Dim>
struct TauAcc {
  double t[Dim * Dim] = {};
};

// Inverts a small row-major matrix in place with KokkosBatched SerialLU +
// SerialSolveLU. Returns false when the matrix is singular.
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

template <int Dim, class Space, class K>
struct IadPair : AllParticles {
  using value_type = TauAcc<Dim>;
  FluidViews<Dim, Space> f;
  TensorView<Dim, Space> C;
  IndexView<Space> singular;

  KOKKOS_INLINE_FUNCTION void interact(int i, int j, const double (&dx)[Dim], double r2, int,
                                       value_type& acc) const {
    const double hi = f.h(i);
    if (r2 >= K::radius * K::radius * hi * hi || r2 == 0.0) return;
    const double inv_h = 1.0 / hi;
    const double w = f.m(j) / f.rho(j) * K::w(math::sqrt(r2) * inv_h, inv_h);
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) acc.t[a * Dim + b] += w * dx[a] * dx[b];
  }
  KOKKOS_INLINE_FUNCTION void finish(int i, const value_type& acc) const {
    double a[Dim * Dim], inv[Dim * Dim];
    for (int k = 0; k < Dim * Dim; ++k) a[k] = acc.t[k];
    const bool ok = invert_small<Dim>(a, inv);
    singular(i) = ok ? 0 : 1;
    for (int k = 0; k < Dim * Dim; ++k) C(i, k) = ok ? inv[k] : 0.0;
  }
};

// C_i for every particle; returns how many tau_i were singular (those
// particles fall back to the kernel gradient).
template <int Dim, class Space, class K>
int compute_iad(const ParticleSet<Dim, Space>& ps, const CellList<Dim, Space>& cells,
                TensorView<Dim, Space>& C, IndexView<Space>& singular) {
  const std::size_t n = ps.size();
  if (C.extent(0) < n) {
    C = TensorView<Dim, Space>("ksph::iad::C", n);
    singular = IndexView<Space>("ksph::iad::singular", n);
  }
  for_each_neighbor("ksph::iad", cells, ps.position(),
                    IadPair<Dim, Space, K>{{}, FluidViews<Dim, Space>::from(ps), C, singular});
  int bad = 0;
  auto s = singular;
  Kokkos::parallel_reduce(
      "ksph::iad::count", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i, int& c) { c += s(i); }, bad);
  return bad;
}

}  // namespace ksph
