// Shock tubes against the exact Riemann solution. Thresholds are regression
// bounds: the errors measured when the scheme was verified (see
// perf/README.md for the resolution ladder), plus about 15 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis/shock_tube_check.hpp"
#include "physics/presets.hpp"

namespace ksph {
namespace {

ShockTubeSetup sod(int n_left, double eta) {
  ShockTubeSetup s;  // Sod: (1, 0, 1) | (0.125, 0, 0.1), x0 = 0.5 on [0, 1], walls
  s.n_left = n_left;
  s.eta = eta;
  return s;
}

void report(const char* name, const ShockTubeResult& r) {
  std::printf("%s: N=%zu steps=%ld L1 rho=%.4e v=%.4e P=%.4e dE/E=%.2e\n", name, r.particles, r.steps,
              r.l1.rho, r.l1.v, r.l1.P, (r.final.total() - r.initial.total()) / r.initial.total());
}

void expect_conserved(const ShockTubeResult& r, double energy_tol) {
  EXPECT_EQ(r.final.mass, r.initial.mass);
  EXPECT_NEAR(r.final.total(), r.initial.total(), energy_tol * r.initial.total());
  EXPECT_EQ(r.h_unconverged, 0);
}

TEST(ShockTube, Sod1DDefaultMethod) {
  const auto r = run_shock_tube<1>(sod(400, 1.0), default_method(1.4, 1), 0.2, 0.1, 0.9);
  report("sod1d default", r);
  EXPECT_LT(r.l1.rho, 3.4e-3);
  EXPECT_LT(r.l1.v, 5.6e-3);
  EXPECT_LT(r.l1.P, 3.2e-3);
  expect_conserved(r, 1e-5);
}

TEST(ShockTube, Sod1DConvergesNearFirstOrder) {
  const auto coarse = run_shock_tube<1>(sod(200, 1.0), default_method(1.4, 1), 0.2, 0.1, 0.9);
  const auto fine = run_shock_tube<1>(sod(800, 1.0), default_method(1.4, 1), 0.2, 0.1, 0.9);
  report("sod1d N_L=200", coarse);
  report("sod1d N_L=800", fine);
  const double order = std::log(coarse.l1.rho / fine.l1.rho) / std::log(4.0);
  std::printf("L1(rho) order %.3f\n", order);
  EXPECT_GT(order, 0.8);
}

TEST(ShockTube, DefaultBeatsTheSeedMethodAtEqualParticleCount) {
  const int n_left = 800;
  const double dx_right = 0.5 / (n_left / 8.0);
  // the seed's fixed h must cover the sparse side: 1.2 right-hand spacings
  const auto seed = run_shock_tube<1>(sod(n_left, 1.2), seed_method(1.2 * dx_right, 1.4), 0.2, 0.1, 0.9);
  const auto ours = run_shock_tube<1>(sod(n_left, 1.0), default_method(1.4, 1), 0.2, 0.1, 0.9);
  report("sod1d seed method", seed);
  report("sod1d default", ours);
  EXPECT_EQ(seed.particles, ours.particles);
  EXPECT_LT(ours.l1.rho, 0.5 * seed.l1.rho);
  EXPECT_LT(ours.l1.v, 0.5 * seed.l1.v);
  EXPECT_LT(ours.l1.P, 0.5 * seed.l1.P);
}

TEST(ShockTube, Sod1DEntropyFormulation) {
  PhysicsOptions o = default_method(1.4, 1);
  o.formulation = Formulation::Entropy;
  const auto r = run_shock_tube<1>(sod(400, 1.0), o, 0.2, 0.1, 0.9);
  report("sod1d entropy", r);
  EXPECT_LT(r.l1.rho, 2.9e-3);
  EXPECT_LT(r.l1.v, 5.4e-3);
  expect_conserved(r, 1e-5);
}

TEST(ShockTube, Sod1DWithIntegralApproachToDerivatives) {
  PhysicsOptions o = default_method(1.4, 1);
  o.gradient = Gradient::IAD;
  const auto r = run_shock_tube<1>(sod(400, 1.0), o, 0.2, 0.1, 0.9);
  report("sod1d iad", r);
  EXPECT_LT(r.l1.rho, 3.9e-3);
  EXPECT_LT(r.l1.v, 6.5e-3);
  expect_conserved(r, 1e-4);
}

TEST(ShockTube, Sod2DPlanarMatches1DExact) {
  const auto r = run_shock_tube<2>(sod(100, 1.5), default_method(1.4, 2), 0.2, 0.1, 0.9);
  report("sod2d", r);
  EXPECT_LT(r.l1.rho, 1.55e-2);
  EXPECT_LT(r.l1.v, 3.0e-2);
  expect_conserved(r, 1e-5);
}

TEST(ShockTube, Sod3DPlanarMatches1DExact) {
  const auto r = run_shock_tube<3>(sod(50, 1.5), default_method(1.4, 3), 0.2, 0.1, 0.9);
  report("sod3d", r);
  EXPECT_LT(r.l1.rho, 3.5e-2);
  EXPECT_LT(r.l1.v, 6.0e-2);
  expect_conserved(r, 1e-5);
}

// The seed report's tube (section 5.1): 5000 | 1000 equal-mass particles on
// [-10, 0] | [0, 10], h = 0.05, dt = 1e-3, t = 0.099. The report gives no
// pressure: we take its constant-entropy model P = A rho^gamma with A = 1,
// gamma = 1.4. Fixed h reproduces the report's disagreement with the exact
// solution; adaptive h removes most of it.
TEST(ShockTube, SeedTubeFixedVersusAdaptiveH) {
  ShockTubeSetup s;
  s.left = {500.0, 0.0, std::pow(500.0, 1.4)};
  s.right = {100.0, 0.0, std::pow(100.0, 1.4)};
  s.x_lo = -10, s.x0 = 0, s.x_hi = 10, s.n_left = 5000, s.eta = 1.2;
  const auto fixed = run_shock_tube<1>(s, seed_method(0.05, 1.4, 1e-3), 0.099, -1.0, 1.0);
  s.eta = 1.0;
  const auto adaptive = run_shock_tube<1>(s, default_method(1.4, 1), 0.099, -1.0, 1.0);
  report("seed tube fixed h", fixed);
  report("seed tube adaptive h", adaptive);
  EXPECT_EQ(fixed.particles, 6000u);
  EXPECT_EQ(fixed.steps, 99);
  EXPECT_LT(adaptive.l1.rho_rel, 0.5 * fixed.l1.rho_rel);
  EXPECT_LT(adaptive.l1.v_rel, 0.5 * fixed.l1.v_rel);
  EXPECT_LT(adaptive.l1.rho_rel, 1.8e-3);
}

}  // namespace
}  // namespace ksph
