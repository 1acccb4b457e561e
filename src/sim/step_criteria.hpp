#pragma once
// A particle's largest stable step: dt_i = min(cfl h / v_sig, f sqrt(h / |a|),
// 0.3 u / |du/dt| while u falls). The global step is the minimum over all
// particles; individual steps (sim/block_timeline.hpp) bin each particle by its own.
#include "physics/fluid_views.hpp"
#include "physics/options.hpp"

namespace ksph {

template <int Dim, class Space>
struct StepCriteria {
  FluidViews<Dim, Space> f;
  double cfl, accel_factor;
  bool energy;

  static StepCriteria from(const ParticleSet<Dim, Space>& ps, const PhysicsOptions& o) {
    return {FluidViews<Dim, Space>::from(ps), o.cfl, o.accel_factor, o.formulation == Formulation::Energy};
  }

  KOKKOS_INLINE_FUNCTION double operator()(int i) const {
    const double h = f.h(i);
    double d = cfl * h / f.vsig(i);
    double a2 = 0.0;
    for (int k = 0; k < Dim; ++k) a2 += f.a(i, k) * f.a(i, k);
    if (a2 > 0.0) d = math::min(d, accel_factor * math::sqrt(h / math::sqrt(a2)));
    if (energy && f.thermal_rate(i) < 0.0) d = math::min(d, 0.3 * f.u(i) / -f.thermal_rate(i));
    return d;
  }
};

}  // namespace ksph
