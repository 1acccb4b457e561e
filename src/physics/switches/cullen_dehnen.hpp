#pragma once
// Cullen & Dehnen (2010), in the simplified form of SPHENIX (Borrow et al.
// 2022, as SWIFT and, with a neighbour-based limiter, Phantom use it): alpha
// follows the time derivative of div v, so it rises as a shock approaches
// (div v falling) rather than once the gas is already compressed:
//   S = H^2 max(0, -d(div v)/dt)   where div v < 0, else 0  (H = kernel support)
//   alpha_loc = alpha_max S / (c^2 + S)
//   alpha = alpha_loc if that is larger, else relaxes towards it:
//   alpha <- (alpha + alpha_loc x) / (1 + x),  x = dt decay c / H
// d(div v)/dt is the change of div v since the particle's last force
// evaluation over the time since then (0 at the first). alpha stays constant
// between evaluations (no rate to drift with).
#include "physics/switches/switch_state.hpp"

namespace ksph {

struct CullenDehnenSwitch {
  static constexpr const char* name = "cullen_dehnen";
  static constexpr bool has_rate = false;

  // SPHENIX's defaults: alpha from 0.1, in [0, 2], decay length 0.05 (in units of H).
  static constexpr double alpha_initial = 0.1, alpha_min = 0.0, alpha_max = 2.0, decay = 0.05;
  static constexpr bool needs_history = true;  // div v at the last evaluation

  template <int Dim, class Space>
  KOKKOS_INLINE_FUNCTION static void update(const FluidViews<Dim, Space>& f, int i, const SwitchState& s) {
    const Real divv = f.divv(i), c = f.c(i), H = s.support * f.h(i);
    const Real ddivv_dt = s.dt > Real(0) ? (divv - s.divv_before) / s.dt : Real(0);
    const Real S = divv < Real(0) ? H * H * (ddivv_dt < Real(0) ? -ddivv_dt : Real(0)) : Real(0);
    const Real alpha_loc = s.alpha_max * S / (c * c + S);
    Real a = f.alpha(i);
    if (alpha_loc > a) {
      a = alpha_loc;
    } else {
      const Real x = s.dt * s.decay * c / H;
      a = (a + alpha_loc * x) / (Real(1) + x);
    }
    f.alpha(i) = a > s.alpha_min ? a : s.alpha_min;
  }
};

}  // namespace ksph
