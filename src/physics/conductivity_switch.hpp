#pragma once
// The conductivity switch of SPHENIX (Borrow et al. 2022, sec. 2.3; as SWIFT
// writes it): each particle carries its own coefficient alpha_D, raised where
// the Laplacian of u is large against u (a contact, a mixing layer), decaying
// on the kernel's signal-crossing time elsewhere, and cut off where the
// viscosity is on (in and behind a shock, where conduction only smears the
// blast and takes energy across the shock):
//   d alpha_D / dt = beta_u H lap(u) / sqrt(u) - (alpha_D - alpha_u_min) v_sig / H
//   alpha_D <= alpha_u (1 - max_neighbours alpha_visc / alpha_visc_max)
// with H the kernel support and lap(u)_i = 2 sum_j m_j / rho_j (u_i - u_j) (1/r) dW_ij/dr.
// One gather pass over the active particles after their viscosity switch
// (the Laplacian, the neighbours' largest alpha), then the update over the
// elapsed time since the particle's last evaluation. Without a viscosity
// switch the viscous cut-off is off (alpha is the same everywhere).
#include "neighbors/neighbor_loop.hpp"
#include "physics/fluid_views.hpp"
#include "physics/options.hpp"

namespace ksph {

template <int Dim, class Space, class K, bool Alpha>
struct ConductivityGradientEval {
  static constexpr int n_sum = 1, n_max = Alpha ? 1 : 0, n_j = 3 + (Alpha ? 1 : 0);  // m, rho, u (, alpha)
  struct I {
    Real h, inv_h, u;
  };
  FluidViews<Dim, Space> f;
  ScalarView<Space> lap_u, alpha_ngb;  // outputs

  KOKKOS_INLINE_FUNCTION I load_i(int i) const { return I{f.h(i), Real(1) / f.h(i), f.u(i)}; }
  KOKKOS_INLINE_FUNCTION double radius(int, const I& iv) const {
    return K::radius * static_cast<double>(iv.h);
  }
  const Real* j_field(int k) const {
    return k == 0 ? f.m.data() : (k == 1 ? f.rho.data() : (k == 2 ? f.u.data() : f.alpha.data()));
  }
  KOKKOS_FORCEINLINE_FUNCTION void pair(const I& iv, const Real (&jv)[n_j], const Real (&)[Dim], Real r2, int,
                                        Real (&sum)[1], Real (&mx)[n_max > 0 ? n_max : 1]) const {
    const Real q = math::sqrt(r2) * iv.inv_h;
    sum[0] = jv[0] / jv[1] * (iv.u - jv[2]) * K::dw_over_r(q, iv.inv_h);  // 0 for j = i
    if constexpr (Alpha) mx[0] = jv[3];
  }
  KOKKOS_INLINE_FUNCTION void finish(int i, const I&, const SumsOf<ConductivityGradientEval>& acc) const {
    lap_u(i) = Real(2) * acc.sum[0];
    if constexpr (Alpha) alpha_ngb(i) = acc.max[0];
  }
};

// Scratch of the switch: the Laplacian of u and the neighbours' largest alpha.
template <class Space>
struct ConductivityScratch {
  ScalarView<Space> lap_u, alpha_ngb;
  void allocate(std::size_t n) {
    if (lap_u.extent(0) >= n) return;
    lap_u = ScalarView<Space>("ksph::conductivity::lap_u", n);
    alpha_ngb = ScalarView<Space>("ksph::conductivity::alpha_ngb", n);
  }
};

// The new alpha_D of particle i (public for tests and nvcc).
struct ConductivityUpdate {
  Real alpha_max, alpha_min, beta, alpha_visc_max;
  bool viscous_limit;
  KOKKOS_INLINE_FUNCTION Real operator()(Real alpha_d, Real lap_u, Real u, Real vsig, Real H, Real dt,
                                         Real alpha_visc_ngb) const {
    const Real grow = u > Real(0) ? beta * H * lap_u / math::sqrt(u) : Real(0);
    Real a = alpha_d + dt * (grow - (alpha_d - alpha_min) * vsig / H);
    a = a > alpha_min ? a : alpha_min;
    const Real cap = viscous_limit ? alpha_max * (Real(1) - alpha_visc_ngb / alpha_visc_max) : alpha_max;
    return a < cap ? a : cap;
  }
};

template <class K, LoopShape Shape, int Dim, class Space, class Elapsed>
void update_conductivity_switch(const ParticleSet<Dim, Space>& ps, const CellList<Dim, Space>& cells,
                                const PhysicsOptions& opt, const ActiveSet<Space>& active,
                                const Elapsed& elapsed, ConductivityScratch<Space>& scratch) {
  if (!opt.conductivity_switch_active() || active.count == 0) return;
  scratch.allocate(ps.size());
  const auto f = FluidViews<Dim, Space>::from(ps);
  const bool alpha = opt.has_alpha_field();
  if (alpha)
    for_each_neighbor<Shape>(
        "ksph::conductivity::gradient", cells, ps.position(),
        ConductivityGradientEval<Dim, Space, K, true>{f, scratch.lap_u, scratch.alpha_ngb}, active);
  else
    for_each_neighbor<Shape>(
        "ksph::conductivity::gradient", cells, ps.position(),
        ConductivityGradientEval<Dim, Space, K, false>{f, scratch.lap_u, scratch.alpha_ngb}, active);
  const ConductivityUpdate up{static_cast<Real>(opt.alpha_u), static_cast<Real>(opt.alpha_u_min),
                              static_cast<Real>(opt.beta_u), static_cast<Real>(opt.alpha_max), alpha};
  const auto alpha_d = ps.scalar(Scalar::DiffusionAlpha);
  const auto lap = scratch.lap_u, ngb = scratch.alpha_ngb;
  const Real support = static_cast<Real>(K::radius);
  Kokkos::parallel_for(
      "ksph::conductivity::update", Kokkos::RangePolicy<Space>(0, active.count), KOKKOS_LAMBDA(int k) {
        const int i = active(k);
        alpha_d(i) = up(alpha_d(i), lap(i), f.u(i), f.vsig(i), support * f.h(i),
                        static_cast<Real>(elapsed(i)), alpha ? ngb(i) : Real(0));
      });
}

}  // namespace ksph
