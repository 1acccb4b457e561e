// IAD matrices: C_i inverts tau_i (checked against a brute-force tau on the
// host), so gradients of linear fields are exact on disordered particles.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/iad.hpp"
#include "scene/uniform_box.hpp"
#include "sim/host_copy.hpp"
#include "sim/simulation.hpp"

namespace ksph {
namespace {

template <int Dim>
void check_iad_inverse() {
  using K = CubicSpline<Dim>;
  Box<Dim> b;
  for (int d = 0; d < Dim; ++d) b.lo[d] = 0, b.extent[d] = 1, b.periodic[d] = true;
  PhysicsOptions o;
  o.kernel = KernelType::Cubic;
  o.eta = 1.2;
  const auto ic = make_uniform_box<Dim>(b, Dim == 2 ? 24 : 8, 1.0, 1.0, Placement::Jittered, 0.5, 4, 1.2);
  Simulation<Dim, K> sim(ic, o);
  auto ps = sim.particles();  // shares the simulation's Views
  CellList<Dim> cells;
  double hmax = 0;
  for (double h : host_scalar(ps, Scalar::SmoothingLength)) hmax = std::max(hmax, h);
  cells.build(make_cell_grid(b, K::radius * hmax, ps.size()), ps.position(), ps.size());
  ps.reorder(cells.permutation());
  cells.mark_reordered();
  IadMatrices<Dim, Kokkos::DefaultExecutionSpace> iad;
  EXPECT_EQ((compute_iad<Dim, Kokkos::DefaultExecutionSpace, K>(ps, cells, iad)), 0);
  const auto C = iad.C;
  auto hC = Kokkos::create_mirror_view(C);
  Kokkos::deep_copy(hC, C);
  std::vector<std::vector<double>> x;
  for (int d = 0; d < Dim; ++d) x.push_back(host_component(ps, Vector::Position, d));
  const auto m = host_scalar(ps, Scalar::Mass), rho = host_scalar(ps, Scalar::Density),
             h = host_scalar(ps, Scalar::SmoothingLength);
  for (std::size_t i = 0; i < ps.size(); i += 37) {
    double tau[Dim][Dim] = {};
    for (std::size_t j = 0; j < ps.size(); ++j) {
      double dx[Dim], r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        dx[d] = x[d][i] - x[d][j];
        dx[d] -= std::round(dx[d]);
        r2 += dx[d] * dx[d];
      }
      const double w = m[j] / rho[j] * K::w(std::sqrt(r2) / h[i], 1.0 / h[i]);
      for (int a = 0; a < Dim; ++a)
        for (int c = 0; c < Dim; ++c) tau[a][c] += w * dx[a] * dx[c];
    }
    for (int a = 0; a < Dim; ++a)
      for (int c = 0; c < Dim; ++c) {
        double prod = 0;
        for (int k = 0; k < Dim; ++k) prod += hC(i, a * Dim + k) * tau[k][c];
        EXPECT_NEAR(prod, a == c ? 1.0 : 0.0, 1e-10) << "particle " << i << " entry " << a << c;
      }
  }
}

TEST(Iad, MatricesInvertTau2D) { check_iad_inverse<2>(); }
TEST(Iad, MatricesInvertTau3D) { check_iad_inverse<3>(); }

TEST(Iad, SmallInverseRejectsSingularMatrices) {
  double a[4] = {1, 2, 2, 4}, inv[4];
  EXPECT_FALSE(invert_small<2>(a, inv));
  double b[4] = {4, 1, 1, 3}, binv[4];
  ASSERT_TRUE(invert_small<2>(b, binv));
  EXPECT_NEAR(binv[0], 3.0 / 11, 1e-14);
  EXPECT_NEAR(binv[1], -1.0 / 11, 1e-14);
  EXPECT_NEAR(binv[3], 4.0 / 11, 1e-14);
}

}  // namespace
}  // namespace ksph
