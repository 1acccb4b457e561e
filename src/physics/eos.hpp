#pragma once
// Equations of state: pressure and sound speed from density and the thermal
// variable of the formulation (u, the entropic function A, or an isothermal
// sound speed).
#include "physics/fluid_views.hpp"
#include "physics/options.hpp"

namespace ksph {

struct Eos {
  Formulation form;
  double gamma;
  double cs;  // isothermal sound speed

  // Specific internal energy from the thermal variable (u or A).
  KOKKOS_INLINE_FUNCTION double internal_energy(double rho, double thermal) const {
    switch (form) {
      case Formulation::Energy:
        return thermal;
      case Formulation::Entropy:
        return thermal * math::pow(rho, gamma - 1.0) / (gamma - 1.0);
      default:
        return cs * cs;  // isothermal: u = c_s^2 per unit mass (P / rho)
    }
  }
  KOKKOS_INLINE_FUNCTION double pressure(double rho, double thermal) const {
    switch (form) {
      case Formulation::Energy:
        return (gamma - 1.0) * rho * thermal;
      case Formulation::Entropy:
        return thermal * math::pow(rho, gamma);
      default:
        return cs * cs * rho;
    }
  }
  KOKKOS_INLINE_FUNCTION double sound_speed(double rho, double P) const {
    return form == Formulation::Isothermal ? cs : math::sqrt(gamma * P / rho);
  }
  // The thermal variable (u or A) of a gas at density rho and pressure P.
  KOKKOS_INLINE_FUNCTION double thermal_from_pressure(double rho, double P) const {
    switch (form) {
      case Formulation::Energy:
        return P / ((gamma - 1.0) * rho);
      case Formulation::Entropy:
        return P / math::pow(rho, gamma);
      default:
        return 0.0;
    }
  }

  static Eos from(const PhysicsOptions& o) { return Eos{o.formulation, o.gamma, o.sound_speed}; }
};

// P and c for every particle (an inactive one's from its predicted rho and u).
template <int Dim, class Space>
void update_thermodynamics(const ParticleSet<Dim, Space>& ps, const PhysicsOptions& opt) {
  const auto f = FluidViews<Dim, Space>::from(ps);
  const Eos eos = Eos::from(opt);
  Kokkos::parallel_for(
      "ksph::eos", Kokkos::RangePolicy<Space>(0, ps.size()), KOKKOS_LAMBDA(int i) {
        const double rho = f.rho(i);
        const double thermal =
            eos.form == Formulation::Energy ? f.u(i) : (eos.form == Formulation::Entropy ? f.A(i) : 0.0);
        const double P = eos.pressure(rho, thermal);
        f.P(i) = P;
        f.c(i) = eos.sound_speed(rho, P);
      });
}

}  // namespace ksph
