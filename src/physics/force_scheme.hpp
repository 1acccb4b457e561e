#pragma once
// Runtime options -> the compiled pair code, once per run. The force pass is
// compiled per viscosity form x conductivity (none, constant, the SPHENIX
// switch's) x gradient, the density pass per
// velocity-derivative need, so each run's loops hold only its own terms. A new
// term is a template parameter of the evaluator plus one line here.
//   with_force_scheme(opt, [&](auto s) { using S = decltype(s); ... S::visc, S::cond, S::iad, S::cond_switch
//   ... });
// (host code only: no device lambda may be written inside the generic lambda)
#include "physics/forces.hpp"

namespace ksph {

template <class Visc, bool Cond, bool IAD, bool CondSwitch = false>
struct ForceScheme {
  using visc = Visc;
  static constexpr bool cond = Cond, iad = IAD, cond_switch = CondSwitch;
};

template <class F>
decltype(auto) with_force_scheme(const PhysicsOptions& o, F&& f) {
  const bool classic = o.viscosity == Viscosity::Classic, cond = o.conduction_active(),
             iad = o.gradient == Gradient::IAD, cond_switch = o.conductivity_switch_active();
  auto pick = [&](auto visc) -> decltype(auto) {
    using V = decltype(visc);
    if (cond_switch)
      return iad ? f(ForceScheme<V, true, true, true>{}) : f(ForceScheme<V, true, false, true>{});
    if (cond) return iad ? f(ForceScheme<V, true, true>{}) : f(ForceScheme<V, true, false>{});
    return iad ? f(ForceScheme<V, false, true>{}) : f(ForceScheme<V, false, false>{});
  };
  return classic ? pick(ClassicViscosity{}) : pick(SignalVelocityViscosity{});
}

template <bool Div, bool Curl>
struct DensityScheme {
  static constexpr bool div = Div, curl = Curl;
};

template <class F>
decltype(auto) with_density_scheme(const PhysicsOptions& o, F&& f) {
  if (o.balsara_active()) return f(DensityScheme<true, true>{});
  if (o.needs_velocity_divergence()) return f(DensityScheme<true, false>{});
  return f(DensityScheme<false, false>{});
}

}  // namespace ksph
