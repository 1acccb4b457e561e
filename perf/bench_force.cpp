// Force-pass benchmark: the same 3D state (a jittered periodic box, ~100
// neighbours, the default or the classic scheme) through each CPU force shape,
// interleaved in one process so machine noise hits every shape alike. Prints
// the best of R repetitions per shape, one CSV row each.
//
//   bench_force [--kokkos-threads=T] [n_per_side] [repetitions] [default|classic]
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <utility>

#include "core/kokkos_args.hpp"
#include "physics/presets.hpp"
#include "scene/uniform_box.hpp"
#include "sim/simulation.hpp"

namespace {
using Space = Kokkos::DefaultHostExecutionSpace;  // the CPU loop shapes run on the host

ksph::PhysicsOptions scheme(const std::string& name) {
  ksph::PhysicsOptions o = ksph::default_method(5.0 / 3.0, 3);
  o.eta = 1.44;  // ~100 neighbours with Wendland C4, as the side-by-side runs
  if (name == "classic") {
    o.kernel = ksph::KernelType::Cubic;
    o.formulation = ksph::Formulation::Entropy;
    o.viscosity_switch = ksph::ViscositySwitch::None;
    o.alpha = 0.8;
    o.balsara = true;
  }
  return o;
}

template <class K, class Shapes>
struct Run {
  ksph::Simulation<3, K, Space, Shapes> sim;
  double best = 1e30;
  Run(const ksph::InitialConditions<3>& ic, const ksph::PhysicsOptions& o) : sim(ic, o) {}
  void once() {
    sim.times().reset();
    sim.compute_forces();
    best = std::min(best, sim.times().seconds(ksph::Phase::Force));
  }
};

template <class K>
void bench(const ksph::InitialConditions<3>& ic, const ksph::PhysicsOptions& o, int reps, const char* name) {
  Run<K, ksph::DefaultShapes<Space>> half(ic, o);
  Run<K, ksph::WindowForceShapes> windows(ic, o);
  Run<K, ksph::CompactForceShapes> compact(ic, o);
  for (int r = 0; r < reps; ++r) half.once(), windows.once(), compact.once();
  const double n = static_cast<double>(ic.size());
  // a named array, not a braced list in the range-for (nvcc's host pass rejects that)
  const std::pair<const char*, double> shapes[] = {
      {"half_shell", half.best}, {"windows", windows.best}, {"compact_list", compact.best}};
  for (const auto& [shape, t] : shapes)
    std::printf("%d,%s,%.0f,%s,%.6f,%.4e\n", Space().concurrency(), name, n, shape, t, n / t);
}
}  // namespace

int main(int argc, char** argv) {
  ksph::KokkosArgs args(argc, argv);
  Kokkos::ScopeGuard guard(args.argc(), args.argv());
  argc = args.argc(), argv = args.argv();
  const int side = argc > 1 ? std::atoi(argv[1]) : 48;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  const std::string name = argc > 3 ? argv[3] : "default";
  ksph::Box<3> box;
  for (int d = 0; d < 3; ++d) box.lo[d] = 0, box.extent[d] = 1, box.periodic[d] = true;
  auto ic = ksph::make_uniform_box<3>(box, side, 1.0, 1.0, ksph::Placement::Jittered, 0.3, 5, 1.44);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0.0, 0.1);
  for (auto& v : ic.v) v = {N(rng), N(rng), N(rng)};  // some shear and compression for the switches
  const auto o = scheme(name);
  std::printf("threads,scheme,particles,shape,force_s,force_particles_per_s\n");
  if (o.kernel == ksph::KernelType::Cubic)
    bench<ksph::CubicSpline<3>>(ic, o, reps, name.c_str());
  else
    bench<ksph::WendlandC4<3>>(ic, o, reps, name.c_str());
  return 0;
}
