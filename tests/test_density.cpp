// Density by summation and the adaptive smoothing length.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/kernel_dispatch.hpp"
#include "scene/uniform_box.hpp"
#include "sim/host_copy.hpp"
#include "sim/simulation.hpp"

namespace ksph {
namespace {

template <int Dim>
Box<Dim> periodic_unit_box() {
  Box<Dim> b;
  for (int d = 0; d < Dim; ++d) b.lo[d] = 0, b.extent[d] = 1, b.periodic[d] = true;
  return b;
}

template <int Dim>
int resolution() {
  return Dim == 1 ? 64 : (Dim == 2 ? 32 : 12);
}

struct Case {
  KernelType kernel;
  double eta;
  double tolerance;  // relative
};

template <int Dim>
void check_lattice_density() {
  // B-splines reproduce a lattice density to well below a percent. Wendland
  // kernels overestimate it at these neighbour numbers (a known bias that falls
  // with the neighbour count: Dehnen & Aly 2012, sect. 5; WendlandBiasFalls).
  for (const Case& c : {Case{KernelType::Cubic, 1.2, 5e-3}, Case{KernelType::Quintic, 1.0, 5e-3},
                        Case{KernelType::WendlandC2, 1.5, 2e-2}, Case{KernelType::WendlandC4, 1.5, 2e-2}}) {
    SCOPED_TRACE(kernel_name(c.kernel));
    PhysicsOptions o;
    o.kernel = c.kernel;
    o.eta = c.eta;
    const auto ic = make_uniform_box<Dim>(periodic_unit_box<Dim>(), resolution<Dim>(), 2.5, 1.0,
                                          Placement::Lattice, 0.0, 1, c.eta);
    with_kernel<Dim>(c.kernel, [&](auto tag) {
      using K = typename decltype(tag)::type;
      Simulation<Dim, K> sim(ic, o);
      EXPECT_EQ(sim.last_density_report().unconverged, 0);
      const auto rho = host_scalar(sim.particles(), Scalar::Density);
      // A lattice is the kernel's best case: the sum reproduces rho = m n to
      // the kernel's interpolation error, well below a percent.
      for (double r : rho) EXPECT_NEAR(r, 2.5, 2.5 * c.tolerance);
      // and every particle of the lattice sees the same density
      for (double r : rho) EXPECT_NEAR(r, rho[0], 1e-10 * rho[0]);
    });
  }
}

TEST(Density, WendlandBiasFallsWithNeighbourNumber) {
  double previous = 1e30;
  for (double eta : {1.3, 1.6, 2.0}) {
    PhysicsOptions o;
    o.kernel = KernelType::WendlandC2;
    o.eta = eta;
    const auto ic =
        make_uniform_box<2>(periodic_unit_box<2>(), 40, 1.0, 1.0, Placement::Lattice, 0.0, 1, eta);
    Simulation<2, WendlandC2<2>> sim(ic, o);
    const double err = std::fabs(host_scalar(sim.particles(), Scalar::Density)[0] - 1.0);
    EXPECT_GT(err, 0.0);
    EXPECT_LT(err, previous) << "eta " << eta;
    previous = err;
  }
}

TEST(Density, LatticeGivesMassTimesNumberDensity1D) { check_lattice_density<1>(); }
TEST(Density, LatticeGivesMassTimesNumberDensity2D) { check_lattice_density<2>(); }
TEST(Density, LatticeGivesMassTimesNumberDensity3D) { check_lattice_density<3>(); }

template <int Dim>
void check_adaptive_h(Placement placement) {
  PhysicsOptions o;  // adaptive h, Wendland C4
  const auto ic =
      make_uniform_box<Dim>(periodic_unit_box<Dim>(), resolution<Dim>(), 1.0, 1.0, placement, 0.4, 7,
                            0.7 * o.eta);  // a poor initial guess on purpose
  Simulation<Dim, WendlandC4<Dim>> sim(ic, o);
  const auto& rep = sim.last_density_report();
  EXPECT_EQ(rep.unconverged, 0);
  EXPECT_EQ(rep.pinned, 0);
  EXPECT_LE(rep.iterations, 15);
  const auto rho = host_scalar(sim.particles(), Scalar::Density);
  const auto h = host_scalar(sim.particles(), Scalar::SmoothingLength);
  const auto m = host_scalar(sim.particles(), Scalar::Mass);
  const auto omega = host_scalar(sim.particles(), Scalar::Omega);
  for (std::size_t i = 0; i < rho.size(); ++i) {
    // rho h^d = m eta^d to the Newton tolerance (|dh|/h < 1e-4, so ~d * 1e-4)
    EXPECT_NEAR(rho[i] * std::pow(h[i] / o.eta, Dim) / m[i], 1.0, Dim * 2e-4);
    EXPECT_TRUE(std::isfinite(omega[i]));
    // near-regular particles have Omega near 1; Poisson clumps may stray far
    if (placement != Placement::Random) EXPECT_NEAR(omega[i], 1.0, 0.5);
  }
}

TEST(Density, AdaptiveHConvergesOnLattice) {
  check_adaptive_h<1>(Placement::Lattice);
  check_adaptive_h<2>(Placement::Lattice);
  check_adaptive_h<3>(Placement::Lattice);
}
TEST(Density, AdaptiveHConvergesOnDisorderedParticles) {
  check_adaptive_h<1>(Placement::Random);
  check_adaptive_h<2>(Placement::Jittered);
  check_adaptive_h<3>(Placement::Jittered);
  check_adaptive_h<2>(Placement::Random);
}

TEST(Density, FixedHKeepsTheGivenSmoothingLength) {
  PhysicsOptions o;
  o.kernel = KernelType::Cubic;
  o.smoothing = SmoothingMode::Fixed;
  o.h_fixed = 0.05;
  const auto ic = make_uniform_box<2>(periodic_unit_box<2>(), 32, 1.0, 1.0, Placement::Jittered);
  Simulation<2, CubicSpline<2>> sim(ic, o);
  EXPECT_EQ(sim.last_density_report().iterations, 1);
  EXPECT_FALSE(sim.particles().has(Scalar::Omega));  // no grad-h terms with fixed h
  for (double h : host_scalar(sim.particles(), Scalar::SmoothingLength)) EXPECT_EQ(h, 0.05);
}

}  // namespace
}  // namespace ksph
