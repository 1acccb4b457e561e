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
// The Laplacian and the neighbours' largest alpha come out of the force pass
// (physics/forces.hpp, ForceEval's CondSwitch: its pairs are a superset of the
// switch's), so the switch costs no neighbour pass of its own; the update
// follows the force pass, over the elapsed time since the particle's last
// evaluation. The alpha_D a force pass uses is therefore the one the
// particle's previous evaluation left: the coefficient lags one step behind
// the Laplacian (before 2026-12-22 a pass of its own ran ahead of the force,
// 10 % of a Sedov 3D run). A snapshot holds alpha_D as updated, so a restart
// continues bitwise. Without a viscosity switch the viscous cut-off is off
// (alpha is the same everywhere).
#include "neighbors/pair_contract.hpp"
#include "physics/fluid_views.hpp"
#include "physics/options.hpp"

namespace ksph {

// What the force pass leaves for the switch: the Laplacian of u and the neighbours' largest alpha.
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

// After the force pass over (at least) the active particles: their alpha_D for the next evaluation.
template <class K, int Dim, class Space, class Elapsed>
void update_conductivity_switch(const ParticleSet<Dim, Space>& ps, const PhysicsOptions& opt,
                                const ActiveSet<Space>& active, const Elapsed& elapsed,
                                const ConductivityScratch<Space>& scratch) {
  if (!opt.conductivity_switch_active() || active.count == 0) return;
  const auto f = FluidViews<Dim, Space>::from(ps);
  const bool alpha = opt.has_alpha_field();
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
