#pragma once
// Morris & Monaghan (1997): alpha rises where the flow converges and decays
// back to alpha_min over tau = h / (decay c):
//   d alpha / dt = max(-div v, 0) (alpha_max - alpha) - (alpha - alpha_min) decay c / h.
// The rate is kept (AlphaRate) and the drift integrates alpha with it, so an
// inactive particle's alpha is predicted like its other attributes.
#include "physics/switches/switch_state.hpp"

namespace ksph {

struct MorrisMonaghanSwitch {
  static constexpr const char* name = "morris_monaghan";
  static constexpr bool has_rate = true;  // AlphaRate, integrated by the drift
  static constexpr bool needs_history = false;

  // Defaults a scene does not set (alpha starts at its maximum and decays).
  static constexpr double alpha_initial = 1.0, alpha_min = 0.1, alpha_max = 1.0, decay = 0.1;

  template <int Dim, class Space>
  KOKKOS_INLINE_FUNCTION static void update(const FluidViews<Dim, Space>& f, int i, const SwitchState& s) {
    const Real a = f.alpha(i), divv = f.divv(i);
    const Real source = (divv < Real(0) ? -divv : Real(0)) * (s.alpha_max - a);
    f.alpha_rate(i) = source - (a - s.alpha_min) * s.decay * f.c(i) / f.h(i);
  }
};

}  // namespace ksph
