// The force and thermal rates do not depend on the loop shape: the half shell
// (each pair once, reactions scattered), the gather windows, the compacted list
// and the GPU team shape give the same accelerations, rates and signal speeds
// (to round-off) for each compiled force scheme, with periodic axes, walls and
// h varying across the box.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "physics/presets.hpp"
#include "scene/uniform_box.hpp"
#include "sim/host_copy.hpp"
#include "sim/simulation.hpp"
#include "sim/upload.hpp"

namespace ksph {
namespace {

template <int Dim>
InitialConditions<Dim> clumpy_box(bool walls) {
  Box<Dim> b;
  for (int d = 0; d < Dim; ++d)
    b.lo[d] = 0, b.extent[d] = 1, b.periodic[d] = !walls || d > 0, b.wall[d] = walls && d == 0;
  auto ic = make_uniform_box<Dim>(b, Dim == 2 ? 40 : 24, 1.0, 1.0, Placement::Jittered, 0.4, 11, 1.4);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> N(0.0, 0.4);
  for (std::size_t i = 0; i < ic.size(); ++i) {
    for (int d = 0; d < Dim; ++d) ic.v[i][d] = N(rng);
    // a dense, hot blob in one corner: h varies by ~2x across the box
    double r2 = 0;
    for (int d = 0; d < Dim; ++d) r2 += (ic.x[i][d] - 0.3) * (ic.x[i][d] - 0.3);
    ic.P[i] *= 1.0 + 9.0 * std::exp(-r2 / 0.02);
    ic.m[i] *= 1.0 + 3.0 * std::exp(-r2 / 0.02);
  }
  return ic;
}

struct Forces {
  std::vector<std::vector<double>> a;
  std::vector<double> rate, vsig;
};

template <int Dim, class K, class Shapes, class Space = Kokkos::DefaultHostExecutionSpace>
Forces forces_of(const InitialConditions<Dim>& ic, const PhysicsOptions& o) {
  Simulation<Dim, K, Space, Shapes> sim(ic, o);
  if constexpr (Shapes::force == LoopShape::HalfShell)
    EXPECT_GE(sim.force_slabs(), 4) << "the half shell ran";
  // map back to initial order by id so every shape is compared particle by particle
  const auto ids = host_ids(sim.particles());
  Forces f;
  auto by_id = [&](const std::vector<double>& v) {
    std::vector<double> out(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) out[ids[k] - 1] = v[k];
    return out;
  };
  for (int d = 0; d < Dim; ++d)
    f.a.push_back(by_id(host_component(sim.particles(), Vector::Acceleration, d)));
  if (sim.particles().has(Scalar::ThermalRate))
    f.rate = by_id(host_scalar(sim.particles(), Scalar::ThermalRate));
  f.vsig = by_id(host_scalar(sim.particles(), Scalar::SignalSpeed));
  return f;
}

void expect_close(const std::vector<double>& got, const std::vector<double>& want, const char* what) {
  ASSERT_EQ(got.size(), want.size());
  double scale = 0;
  for (double w : want) scale = std::max(scale, std::fabs(w));
  ASSERT_GT(scale, 0.0) << what;
  for (std::size_t i = 0; i < want.size(); ++i)
    ASSERT_NEAR(got[i], want[i], 1e-10 * scale) << what << " of particle " << i;
}

template <int Dim, class K>
void check_shapes(const PhysicsOptions& o, bool walls) {
  const auto ic = clumpy_box<Dim>(walls);
  // the CPU shapes on the host; the default and the GPU shape on the default
  // space (on a CUDA build: the device)
  using Device = Kokkos::DefaultExecutionSpace;
  const Forces ref = forces_of<Dim, K, WindowForceShapes>(ic, o);
  for (const Forces& f :
       {forces_of<Dim, K, DefaultShapes<Device>, Device>(ic, o), forces_of<Dim, K, CompactForceShapes>(ic, o),
        forces_of<Dim, K, TeamShapes, Device>(ic, o)}) {
    for (int d = 0; d < Dim; ++d) expect_close(f.a[d], ref.a[d], "acceleration");
    if (!ref.rate.empty()) expect_close(f.rate, ref.rate, "thermal rate");
    expect_close(f.vsig, ref.vsig, "signal speed");
  }
}

PhysicsOptions classic_scheme() {
  PhysicsOptions o;
  o.kernel = KernelType::Cubic;
  o.formulation = Formulation::Entropy;
  o.viscosity_switch = ViscositySwitch::None;
  o.alpha = 0.8;
  o.balsara = true;
  return o;
}

TEST(ForceShapes, DefaultSchemeAgrees2D) {
  for (bool walls : {false, true}) check_shapes<2, WendlandC4<2>>(PhysicsOptions{}, walls);
}
TEST(ForceShapes, DefaultSchemeAgrees3D) {
  for (bool walls : {false, true}) check_shapes<3, WendlandC4<3>>(PhysicsOptions{}, walls);
}
TEST(ForceShapes, ClassicSchemeAgrees3D) { check_shapes<3, CubicSpline<3>>(classic_scheme(), true); }
TEST(ForceShapes, SeedMethodAgrees2D) {
  check_shapes<2, CubicSpline<2>>(seed_method(0.05, 1.4), true);  // MG83 viscosity, fixed h
}
TEST(ForceShapes, IadAgrees2D) {
  PhysicsOptions o;
  o.gradient = Gradient::IAD;
  check_shapes<2, WendlandC4<2>>(o, true);
}

// The SPHENIX conductivity switch reads its Laplacian of u and the
// neighbours' largest viscosity alpha from the force pass's pairs: every
// shape's values against a brute-force sum over all pairs (periodic box, the
// nearest image; alpha set at random per particle, which the first
// evaluation, over no elapsed time, keeps).
template <int Dim, class K, class Shapes, class Space = Kokkos::DefaultHostExecutionSpace>
void check_switch_sums(const PhysicsOptions& o) {
  const auto ic = clumpy_box<Dim>(false);
  auto ps = upload<Dim, Space>(ic, o);
  {
    auto a = Kokkos::create_mirror_view(ps.scalar(Scalar::ViscosityAlpha));
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> U(o.alpha_min, o.alpha_max);
    for (std::size_t i = 0; i < ps.size(); ++i) a(i) = static_cast<Real>(U(rng));
    Kokkos::deep_copy(ps.scalar(Scalar::ViscosityAlpha), a);
  }
  Simulation<Dim, K, Space, Shapes> sim(std::move(ps), ic.box, o,
                                        typename Simulation<Dim, K, Space, Shapes>::FromParticles{});
  if constexpr (Shapes::force == LoopShape::HalfShell)
    EXPECT_GE(sim.force_slabs(), 4) << "the half shell ran";
  const auto& p = sim.particles();
  std::vector<std::vector<double>> x;
  for (int d = 0; d < Dim; ++d) x.push_back(host_component(p, Vector::Position, d));
  const auto h = host_scalar(p, Scalar::SmoothingLength), m = host_scalar(p, Scalar::Mass),
             rho = host_scalar(p, Scalar::Density), u = host_scalar(p, Scalar::InternalEnergy),
             alpha = host_scalar(p, Scalar::ViscosityAlpha);
  auto copy = [&](const ScalarView<Space>& v) {
    auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    return std::vector<double>(hv.data(), hv.data() + p.size());
  };
  const auto lap = copy(sim.conductivity_sums().lap_u), ngb = copy(sim.conductivity_sums().alpha_ngb);
  const std::size_t n = p.size(), stride = Dim == 3 ? 5 : 1;  // every 5th particle in 3D: enough, and fast
  std::vector<double> lap_ref(n, 0.0), ngb_ref(alpha);
  double scale = 0.0;
  for (std::size_t i = 0; i < n; i += stride) {
    const double R = K::radius * h[i];
    for (std::size_t j = 0; j < n; ++j) {
      double r2 = 0.0;
      for (int d = 0; d < Dim; ++d) {
        double dx = x[d][i] - x[d][j];
        dx -= ic.box.extent[d] * std::round(dx / ic.box.extent[d]);  // the nearest image
        r2 += dx * dx;
      }
      if (r2 >= R * R) continue;
      const double q = std::sqrt(r2) / h[i];
      lap_ref[i] += 2.0 * m[j] / rho[j] * (u[i] - u[j]) * K::dw_over_r(q, 1.0 / h[i]);
      ngb_ref[i] = std::max(ngb_ref[i], alpha[j]);
    }
    scale = std::max(scale, std::fabs(lap_ref[i]));
  }
  ASSERT_GT(scale, 0.0) << "u varies: the Laplacian is not zero";
  int raised = 0;  // particles whose neighbours' largest alpha is not their own
  for (std::size_t i = 0; i < n; i += stride) {
    ASSERT_NEAR(lap[i], lap_ref[i], 1e-9 * scale) << "lap u of slot " << i;
    ASSERT_EQ(ngb[i], ngb_ref[i]) << "neighbours' largest alpha of slot " << i;
    raised += ngb_ref[i] > alpha[i];
  }
  EXPECT_GT(raised, static_cast<int>(n / stride / 2));
}

PhysicsOptions sphenix_scheme() {
  PhysicsOptions o;
  o.kernel = KernelType::Cubic;
  o.conductivity_switch = ConductivitySwitch::Sphenix;
  return o;
}

TEST(ForceShapes, ConductivitySwitchSumsMatchBruteForce3D) {
  using Device = Kokkos::DefaultExecutionSpace;
  const PhysicsOptions o = sphenix_scheme();
  check_switch_sums<3, CubicSpline<3>, WindowForceShapes>(o);
  check_switch_sums<3, CubicSpline<3>, DefaultShapes<Device>, Device>(o);
  check_switch_sums<3, CubicSpline<3>, CompactForceShapes>(o);
  check_switch_sums<3, CubicSpline<3>, TeamShapes, Device>(o);
}
TEST(ForceShapes, ConductivitySwitchSumsMatchBruteForce2DIad) {
  using Device = Kokkos::DefaultExecutionSpace;
  PhysicsOptions o = sphenix_scheme();
  o.gradient = Gradient::IAD;
  check_switch_sums<2, CubicSpline<2>, DefaultShapes<Device>, Device>(o);
  check_switch_sums<2, CubicSpline<2>, WindowForceShapes>(o);
}

// The force grid's coarse cells (sim/force_recipe.hpp): on CPUs with adaptive h
// wide enough that a row of cells across the support's diameter holds
// kRowParticles particles, never narrower than the support R; 1D and a fixed h keep R.
// The force grid of n particles at typical h in the periodic unit box, on the host.
template <int Dim, class K>
CellGrid<Dim> unit_box_force_grid(double h, SmoothingMode mode, double eta, std::size_t n) {
  Box<Dim> b;
  for (int d = 0; d < Dim; ++d) b.lo[d] = 0, b.extent[d] = 1, b.periodic[d] = true;
  PhysicsOptions o;
  o.eta = eta;
  o.smoothing = mode;
  return force_cell_grid<Dim, K, Kokkos::DefaultHostExecutionSpace>(b, h, n, o);
}

// The coarse cell width of a lattice of side^Dim particles at h = eta / side.
template <int Dim, class K>
double force_width(double eta, SmoothingMode mode, int side) {
  std::size_t n = 1;
  for (int d = 0; d < Dim; ++d) n *= side;
  return unit_box_force_grid<Dim, K>(eta / side, mode, eta, n).width;
}

TEST(ForceShapes, CoarseCellsHoldTheRowsParticles) {
  const int side = 48;
  const double dx = 1.0 / side;
  // 3D cubic at 48 neighbours: width^2 * 2R = 55 particle volumes, about 1.6 R
  {
    const double eta = 1.1272, R = CubicSpline<3>::radius * eta * dx;
    const double w = force_width<3, CubicSpline<3>>(eta, SmoothingMode::Adaptive, side);
    EXPECT_NEAR(w * w * 2.0 * R / (dx * dx * dx), kRowParticles<3> * kCellWidthPad * kCellWidthPad, 1e-12);
    EXPECT_GT(w, 1.5 * R);
  }
  // 2D Wendland C4 at eta 1.5: width * 2R = 32 particle areas
  {
    const double eta = 1.5, R = WendlandC4<2>::radius * eta * dx;
    const double w = force_width<2, WendlandC4<2>>(eta, SmoothingMode::Adaptive, side);
    EXPECT_NEAR(w * 2.0 * R / (dx * dx), kRowParticles<2> * kCellWidthPad, 1e-12);
  }
  // many neighbours: the rows are long enough at R already
  {
    const double eta = 2.2, R = WendlandC4<3>::radius * eta * dx;
    EXPECT_DOUBLE_EQ((force_width<3, WendlandC4<3>>(eta, SmoothingMode::Adaptive, side)), R * kCellWidthPad);
  }
  // 1D and a fixed h follow the support
  // (eta 2.5 in 1D: at eta 1 the cell count cap near 2n widens the cells anyway)
  EXPECT_DOUBLE_EQ((force_width<1, CubicSpline<1>>(2.5, SmoothingMode::Adaptive, 400)),
                   2.0 * 2.5 / 400 * kCellWidthPad);
  EXPECT_DOUBLE_EQ((force_width<3, CubicSpline<3>>(1.1272, SmoothingMode::Fixed, side)),
                   2.0 * 1.1272 * dx * kCellWidthPad);
}

// One rank's and several ranks' typical h differ in the last bits (a sum of
// ln h in another order); where the width falls on an exact fraction of the
// box, they must still give one cell count, or the ranks' grids differ from
// one rank's. Both paths: the support R (1D at eta 2.5 and n = 400: R = 1/80;
// a fixed h of 1/64: R = 1/32; 2D at eta 2.5 and n = 80^2, too many
// neighbours to widen: R = 1/16) and the widened width.
template <int Dim, class K>
void expect_one_count_around(double h, SmoothingMode mode, double eta, std::size_t n) {
  const auto grid = [&](double s) { return unit_box_force_grid<Dim, K>(h * s, mode, eta, n); };
  const auto mid = grid(1.0);
  for (double s : {1.0 - 1e-13, 1.0 + 1e-13})
    for (int d = 0; d < Dim; ++d)
      EXPECT_EQ(grid(s).n[d], mid.n[d]) << "h " << h << " x " << s << ", axis " << d;
}

TEST(ForceShapes, TheCellCountDoesNotHangOnTheTypicalHsLastBits) {
  expect_one_count_around<1, CubicSpline<1>>(2.5 / 400, SmoothingMode::Adaptive, 2.5, 400);
  expect_one_count_around<3, CubicSpline<3>>(1.0 / 64, SmoothingMode::Fixed, 1.2, std::size_t(1) << 20);
  expect_one_count_around<2, WendlandC4<2>>(2.5 / 80, SmoothingMode::Adaptive, 2.5, 80 * 80);
  // the widened 2D width at eta 1.5 and n = 64^2: 32 dx^2 / 2R = 8 dx / eta = 1/12 of the box
  expect_one_count_around<2, WendlandC4<2>>(1.5 / 64, SmoothingMode::Adaptive, 1.5, 64 * 64);
}

}  // namespace
}  // namespace ksph
