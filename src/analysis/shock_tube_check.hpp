#pragma once
// Runs a shock tube to t_end and measures it against the exact Riemann
// solution: the verification behind the tests and the resolution ladder.
#include <chrono>

#include "analysis/error_norms.hpp"
#include "physics/kernel_dispatch.hpp"
#include "scene/shock_tube.hpp"
#include "sim/host_copy.hpp"
#include "sim/simulation.hpp"

namespace ksph {

struct ShockTubeResult {
  std::size_t particles = 0;
  long steps = 0;
  double wall_seconds = 0;
  L1Errors l1;
  Diagnostics initial, final;
  int h_unconverged = 0;
};

// L1 over the particles with lo <= x <= hi (the tube's x coordinate).
template <int Dim>
ShockTubeResult run_shock_tube(const ShockTubeSetup& setup, const PhysicsOptions& opt, double t_end,
                               double lo, double hi) {
  return with_kernel<Dim>(opt.kernel, [&](auto tag) {
    using K = typename decltype(tag)::type;
    const auto ic = make_shock_tube<Dim>(setup);
    const auto t0 = std::chrono::steady_clock::now();
    Simulation<Dim, K> sim(ic, opt);
    ShockTubeResult r;
    r.initial = sim.diagnostics();
    sim.advance_to(t_end);
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.final = sim.diagnostics();
    r.particles = sim.particles().size();
    r.steps = sim.steps();
    r.h_unconverged = sim.last_density_report().unconverged;
    const auto& ps = sim.particles();
    const ExactRiemann exact(setup.left, setup.right, opt.gamma, setup.x0);
    r.l1 = l1_errors(
        host_component(ps, Vector::Position, 0), host_scalar(ps, Scalar::Density),
        host_component(ps, Vector::Velocity, 0), host_scalar(ps, Scalar::Pressure),
        [&](double x) { return exact.sample(x, t_end); }, lo, hi);
    return r;
  });
}

}  // namespace ksph
