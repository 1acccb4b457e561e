// Prints a bit-exact digest of a short 2D hydro run (positions, velocities,
// internal energies in id order). CTest runs it with 1 and 2 OpenMP threads and
// requires the same digest.
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>

#include "core/kokkos_args.hpp"
#include "scene/uniform_box.hpp"
#include "sim/host_copy.hpp"
#include "sim/simulation.hpp"

int main(int argc, char** argv) {
  ksph::KokkosArgs args(argc, argv);
  Kokkos::ScopeGuard guard(args.argc(), args.argv());
  using namespace ksph;
  Box<2> b;
  b.lo = {0, 0}, b.extent = {1, 1}, b.periodic = {true, false}, b.wall = {false, true};
  auto ic = make_uniform_box<2>(b, 40, 1.0, 1.0, Placement::Jittered, 0.4, 3, 1.5);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> N(0.0, 0.3);
  for (auto& v : ic.v) v = {N(rng), N(rng)};
  PhysicsOptions o;
  o.balsara = true;
  Simulation<2, WendlandC4<2>> sim(ic, o);
  for (int s = 0; s < 25; ++s) sim.step(sim.stable_dt());
  const auto ids = host_ids(sim.particles());
  const std::vector<std::vector<double>> fields = {host_component(sim.particles(), Vector::Position, 0),
                                                   host_component(sim.particles(), Vector::Position, 1),
                                                   host_component(sim.particles(), Vector::Velocity, 0),
                                                   host_component(sim.particles(), Vector::Velocity, 1),
                                                   host_scalar(sim.particles(), Scalar::InternalEnergy),
                                                   host_scalar(sim.particles(), Scalar::ViscosityAlpha)};
  std::map<ParticleId, std::size_t> order;
  for (std::size_t i = 0; i < ids.size(); ++i) order[ids[i]] = i;
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (const auto& [id, i] : order)
    for (const auto& f : fields) {
      unsigned char bytes[8];
      std::memcpy(bytes, &f[i], 8);
      for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
    }
  std::printf("threads=%d t=%.6f digest=%016llx\n", Kokkos::DefaultExecutionSpace().concurrency(), sim.time(),
              static_cast<unsigned long long>(hash));
  return 0;
}
