#pragma once
// Kick-drift-kick leapfrog in predictor-corrector form, for global and
// individual steps alike:
//   drift (every particle, by the substep dt):
//     x += (v + a dt/2) dt, v += a dt, thermal += rate dt, alpha += alpha_rate dt (a switch with a rate)
//   forces at the predicted state (the active particles)
//   closing kick (the active particles, each by the step s it took):
//     v += (a_new - a) s/2, thermal += (rate_new - rate) s/2
// which is the leapfrog v(n+1) = v(n+1/2) + a(n+1) s/2 without storing v(n+1/2).
// A particle drifted over several substeps with its old a is exactly its
// predicted state, so a neighbour reads it at the current time.
// Periodic axes wrap positions; walls reflect particles that cross them.
#include "core/box.hpp"
#include "neighbors/pair_contract.hpp"
#include "physics/fluid_views.hpp"
#include "physics/options.hpp"

namespace ksph {

// predict_rho: also predict rho with h (rho h^d constant), for inactive
// particles under individual steps (active ones recompute both).
template <int Dim, class Space>
void drift(const ParticleSet<Dim, Space>& ps, const Box<Dim>& box, const PhysicsOptions& opt, double dt) {
  const auto f = FluidViews<Dim, Space>::from(ps);
  const DeviceBox<Dim> g(box);
  const bool thermal = ps.has(Scalar::ThermalRate), energy = ps.has(Scalar::InternalEnergy);
  const bool alpha = opt.has_alpha_rate();
  const double amin = opt.alpha_min, amax = opt.alpha_max;
  const bool predict_h = opt.smoothing == SmoothingMode::Adaptive && ps.has(Scalar::DivV);
  const bool predict_rho = predict_h && opt.individual_steps_active();
  Kokkos::parallel_for(
      "ksph::predict", Kokkos::RangePolicy<Space>(0, ps.size()), KOKKOS_LAMBDA(int i) {
        for (int d = 0; d < Dim; ++d) {
          double x = f.x(i, d) + (f.v(i, d) + 0.5 * dt * f.a(i, d)) * dt;
          double v = f.v(i, d) + dt * f.a(i, d);
          const double lo = g.lo[d], hi = g.lo[d] + g.extent[d];
          if (g.periodic[d]) {
            x -= g.extent[d] * math::floor((x - lo) / g.extent[d]);
            if (x >= hi || x < lo) x = lo;  // round-off at the faces
          } else if (x < lo || x > hi) {
            // a particle crossing a face is reflected (walls, and open faces too,
            // which have no ghosts but must keep particles inside)
            x = x < lo ? 2.0 * lo - x : 2.0 * hi - x;
            x = math::min(math::max(x, lo), hi);
            v = -v;
            f.a(i, d) = -f.a(i, d);
          }
          f.x(i, d) = x;
          f.v(i, d) = v;
        }
        if (thermal) {
          auto& q = energy ? f.u(i) : f.A(i);
          q += dt * f.thermal_rate(i);
          if (q < 0.0) q = 0.0;
        }
        if (alpha) f.alpha(i) = math::min(amax, math::max(amin, f.alpha(i) + dt * f.alpha_rate(i)));
        // first guess for the h iteration: d ln h / dt = div v / d (from rho h^d = const)
        if (predict_h) {
          const double s = math::min(1.25, math::max(0.8, 1.0 + dt * f.divv(i) / Dim));
          f.h(i) *= s;
          if (predict_rho) {
            double sd = s;
            for (int d = 1; d < Dim; ++d) sd *= s;
            f.rho(i) /= sd;
          }
        }
      });
}

// The closing kick of the active particles; step(i) is the length of i's step.
template <int Dim, class Space, class StepOf>
void kick(const ParticleSet<Dim, Space>& ps, const VectorView<Dim, Space>& a_new,
          const ScalarView<Space>& rate_new, const ActiveSet<Space>& active, const StepOf& step) {
  const auto f = FluidViews<Dim, Space>::from(ps);
  const bool thermal = ps.has(Scalar::ThermalRate), energy = ps.has(Scalar::InternalEnergy);
  Kokkos::parallel_for(
      "ksph::correct", Kokkos::RangePolicy<Space>(0, active.count), KOKKOS_LAMBDA(int k) {
        const int i = active(k);
        const double dt = step(i);
        for (int d = 0; d < Dim; ++d) {
          f.v(i, d) += 0.5 * dt * (a_new(i, d) - f.a(i, d));
          f.a(i, d) = a_new(i, d);
        }
        if (thermal) {
          auto& q = energy ? f.u(i) : f.A(i);
          q += 0.5 * dt * (rate_new(i) - f.thermal_rate(i));
          if (q < 0.0) q = 0.0;
          f.thermal_rate(i) = rate_new(i);
        }
      });
}

// Every particle's step is the same dt.
struct SameStep {
  double dt;
  KOKKOS_INLINE_FUNCTION double operator()(int) const { return dt; }
};

}  // namespace ksph
