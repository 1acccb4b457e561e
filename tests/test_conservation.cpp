// Conservation: momentum to round-off in periodic boxes (antisymmetric pair
// terms), energy to integrator accuracy, mass exactly, and walls that keep
// every particle inside.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scene/uniform_box.hpp"
#include "sim/host_copy.hpp"
#include "sim/simulation.hpp"

namespace ksph {
namespace {

template <int Dim>
InitialConditions<Dim> random_velocity_box(bool periodic, int res, double vscale, unsigned seed) {
  Box<Dim> b;
  for (int d = 0; d < Dim; ++d) b.lo[d] = 0, b.extent[d] = 1, b.periodic[d] = periodic, b.wall[d] = !periodic;
  auto ic = make_uniform_box<Dim>(b, res, 1.0, 1.0, Placement::Jittered, 0.3, seed, 1.5);
  std::mt19937_64 rng(seed + 1);
  std::normal_distribution<double> N(0.0, vscale);
  for (auto& v : ic.v)
    for (int d = 0; d < Dim; ++d) v[d] = N(rng);
  return ic;
}

template <int Dim>
double momentum_scale(const Diagnostics& d, const InitialConditions<Dim>& ic) {
  double s = 0;
  for (std::size_t i = 0; i < ic.size(); ++i)
    for (int k = 0; k < Dim; ++k) s += ic.m[i] * std::fabs(ic.v[i][k]);
  return s + d.mass;
}

template <int Dim>
void check_periodic_momentum(PhysicsOptions o) {
  const auto ic = random_velocity_box<Dim>(true, Dim == 2 ? 24 : 10, 0.5, 11);
  Simulation<Dim, WendlandC4<Dim>> sim(ic, o);
  const Diagnostics d0 = sim.diagnostics();
  for (int s = 0; s < 40; ++s) sim.step(sim.stable_dt());
  const Diagnostics d1 = sim.diagnostics();
  const double scale = momentum_scale(d0, ic);
  for (int k = 0; k < Dim; ++k) {
    EXPECT_NEAR(d1.momentum[k], d0.momentum[k], 1e-13 * scale) << "axis " << k;
  }
  EXPECT_EQ(d1.mass, d0.mass);
  // an isothermal gas radiates what viscosity dissipates; otherwise energy is kept
  if (o.formulation != Formulation::Isothermal) EXPECT_NEAR(d1.total(), d0.total(), 2e-3 * d0.total());
}

TEST(Conservation, MomentumToRoundOffInPeriodicBox2D) {
  check_periodic_momentum<2>(PhysicsOptions{});
  PhysicsOptions o;
  o.balsara = true;
  o.formulation = Formulation::Entropy;
  check_periodic_momentum<2>(o);
  o = PhysicsOptions{};
  o.gradient = Gradient::IAD;
  check_periodic_momentum<2>(o);
  o = PhysicsOptions{};
  o.viscosity = Viscosity::Classic;
  o.formulation = Formulation::Isothermal;
  check_periodic_momentum<2>(o);
}

TEST(Conservation, MomentumToRoundOffInPeriodicBox3D) { check_periodic_momentum<3>(PhysicsOptions{}); }

// An inviscid periodic sound wave: no dissipation, so the energy error is the
// integrator's (second order in dt) plus the h iteration's (its tolerance).
double sound_wave_energy_error(double cfl, double h_tolerance, double t_end) {
  Box<1> b;
  b.lo[0] = 0, b.extent[0] = 1, b.periodic[0] = true;
  auto ic = make_uniform_box<1>(b, 200, 1.0, 0.6, Placement::Lattice, 0.0, 1, 1.5);
  for (std::size_t i = 0; i < ic.size(); ++i) ic.v[i][0] = 1e-2 * std::sin(2 * M_PI * ic.x[i][0]);
  PhysicsOptions o;
  o.viscosity = Viscosity::None;
  o.conductivity = false;
  o.cfl = cfl;
  o.h_tolerance = h_tolerance;
  Simulation<1, WendlandC4<1>> sim(ic, o);
  const double e0 = sim.diagnostics().total();
  double worst = 0;
  while (sim.time() < t_end) {
    sim.step(sim.stable_dt());
    worst = std::max(worst, std::fabs(sim.diagnostics().total() - e0) / e0);
  }
  return worst;
}

TEST(Conservation, EnergyErrorIsSecondOrderAndBounded) {
  const double coarse = sound_wave_energy_error(0.3, 1e-8, 1.0);
  const double fine = sound_wave_energy_error(0.15, 1e-8, 1.0);
  const double loose = sound_wave_energy_error(0.3, 1e-4, 1.0);
  std::printf("energy error over one sound crossing: cfl 0.3 %.3e, cfl 0.15 %.3e, h tolerance 1e-4 %.3e\n",
              coarse, fine, loose);
  EXPECT_LT(coarse, 1e-9);
  EXPECT_LT(fine, 0.35 * coarse);  // halving dt quarters the error
  EXPECT_LT(loose, 1e-6);          // the default h tolerance costs more than the integrator
  // bounded over many crossings: no secular growth beyond the h-tolerance level
  EXPECT_LT(sound_wave_energy_error(0.3, 1e-8, 5.0), 2e-9);
}

TEST(Conservation, WallsKeepEveryParticleInside) {
  const auto ic = random_velocity_box<2>(false, 20, 3.0, 5);  // fast particles hit the walls often
  Simulation<2, WendlandC4<2>> sim(ic, PhysicsOptions{});
  const double m0 = sim.diagnostics().mass;
  for (int s = 0; s < 100; ++s) sim.step(sim.stable_dt());
  for (int d = 0; d < 2; ++d) {
    for (double x : host_component(sim.particles(), Vector::Position, d)) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
  }
  EXPECT_EQ(sim.particles().size(), ic.size());
  EXPECT_EQ(sim.diagnostics().mass, m0);
  const double e0 = [&] {
    double e = 0;
    for (std::size_t i = 0; i < ic.size(); ++i)
      e += 0.5 * ic.m[i] * (ic.v[i][0] * ic.v[i][0] + ic.v[i][1] * ic.v[i][1]);
    return e;
  }();
  // walls do no work: total energy (kinetic + thermal) is kept to integrator accuracy
  EXPECT_NEAR(sim.diagnostics().total(), e0 + 1.0 / (5.0 / 3.0 - 1.0), 5e-3 * e0);
}

TEST(Conservation, AntisymmetricPairForcesGiveZeroNetForce) {
  // Net force on all particles of a periodic box sums to zero at every evaluation.
  const auto ic = random_velocity_box<3>(true, 8, 1.0, 3);
  Simulation<3, CubicSpline<3>> sim(ic, [] {
    PhysicsOptions o;
    o.kernel = KernelType::Cubic;
    o.eta = 1.2;
    o.balsara = true;
    return o;
  }());
  const auto m = host_scalar(sim.particles(), Scalar::Mass);
  double scale = 0;
  for (int d = 0; d < 3; ++d) {
    const auto a = host_component(sim.particles(), Vector::Acceleration, d);
    double net = 0;
    for (std::size_t i = 0; i < a.size(); ++i) net += m[i] * a[i], scale += m[i] * std::fabs(a[i]);
    EXPECT_NEAR(net, 0.0, 1e-13 * scale) << "axis " << d;
  }
  EXPECT_GT(scale, 0.0);
}

}  // namespace
}  // namespace ksph
