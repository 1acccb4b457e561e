// Kernel normalisation, gradients and smoothness in 1, 2 and 3 dimensions.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/kernels.hpp"

namespace ksph {
namespace {

// Integral of g(r) over d-dimensional space for a radial g, by the midpoint rule in r.
template <int Dim, class G>
double radial_integral(G g, double rmax, int n = 200000) {
  const double dr = rmax / n;
  double s = 0;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * dr;
    const double shell = Dim == 1 ? 2.0 : (Dim == 2 ? 2.0 * M_PI * r : 4.0 * M_PI * r * r);
    s += g(r) * shell * dr;
  }
  return s;
}

template <class K>
class KernelTest : public ::testing::Test {};
using Kernels =
    ::testing::Types<CubicSpline<1>, CubicSpline<2>, CubicSpline<3>, QuinticSpline<1>, QuinticSpline<2>,
                     QuinticSpline<3>, WendlandC2<1>, WendlandC2<2>, WendlandC2<3>, WendlandC4<1>,
                     WendlandC4<2>, WendlandC4<3>, WendlandC6<1>, WendlandC6<2>, WendlandC6<3>>;
TYPED_TEST_SUITE(KernelTest, Kernels);

TYPED_TEST(KernelTest, IntegratesToOne) {
  using K = TypeParam;
  for (double h : {0.3, 1.0, 2.5}) {
    const double integral =
        radial_integral<K::dim>([&](double r) { return K::w(r / h, 1.0 / h); }, K::radius * h);
    EXPECT_NEAR(integral, 1.0, 1e-8) << "h = " << h;
  }
}

TYPED_TEST(KernelTest, CompactSupportAndPositive) {
  using K = TypeParam;
  EXPECT_EQ(K::w(K::radius, 1.0), 0.0);
  EXPECT_EQ(K::w(K::radius + 0.3, 1.0), 0.0);
  EXPECT_EQ(K::dw(K::radius + 0.3, 1.0), 0.0);
  for (double q = 0; q < K::radius; q += 0.01) {
    EXPECT_GT(K::w(q, 1.0), 0.0) << q;
    EXPECT_LE(K::dw(q, 1.0), 0.0) << q;  // monotonically decreasing
  }
}

TYPED_TEST(KernelTest, GradientIntegratesToZero) {
  // The integral of grad W over a ball around a shifted point x0 is zero; the
  // x-component of grad W(x - x0) summed on a fine lattice must vanish.
  using K = TypeParam;
  constexpr int D = K::dim;
  const double h = 1.0, dx = D == 3 ? 0.04 : 0.01, x0 = 0.0123;
  const int n = static_cast<int>(std::ceil(K::radius * h / dx)) + 2;
  double sum = 0, abs_sum = 0;
  int idx[3] = {-n, -n, -n};
  for (;;) {
    double r2 = 0, xs = 0;
    for (int d = 0; d < D; ++d) {
      const double c = idx[d] * dx - (d == 0 ? x0 : 0.0);
      r2 += c * c;
      if (d == 0) xs = c;
    }
    const double r = std::sqrt(r2);
    if (r > 0) {
      const double g = K::dw(r / h, 1.0 / h) * xs / r * std::pow(dx, D);
      sum += g;
      abs_sum += std::fabs(g);
    }
    int d = 0;
    while (d < D && ++idx[d] > n) idx[d++] = -n;
    if (d == D) break;
  }
  EXPECT_GT(abs_sum, 0.1);
  EXPECT_NEAR(sum / abs_sum, 0.0, 1e-6);
}

TYPED_TEST(KernelTest, DerivativesMatchFiniteDifferences) {
  using K = TypeParam;
  const double eps = 1e-6;
  for (double q = 0.05; q < K::radius; q += 0.0537) {
    const double fd = (K::w(q + eps, 1.0) - K::w(q - eps, 1.0)) / (2 * eps);
    EXPECT_NEAR(K::dw(q, 1.0), fd, 1e-6) << "dW/dr at q = " << q;
    const double r = 0.8 * q, h = 0.8;
    const double fd_h =
        (K::w(r / (h + eps), 1.0 / (h + eps)) - K::w(r / (h - eps), 1.0 / (h - eps))) / (2 * eps);
    EXPECT_NEAR(K::dw_dh(r / h, 1.0 / h), fd_h, 1e-5) << "dW/dh at q = " << q;
  }
}

// (1/r) dW/dr, which the pair loops use, is dW/dr over r, finite at r = 0 and zero outside.
TYPED_TEST(KernelTest, GradientOverRMatchesDwOverR) {
  using K = TypeParam;
  const double h = 0.7;
  for (double q = 0.013; q < K::radius; q += 0.0411) {
    const double r = q * h;
    EXPECT_NEAR(K::dw_over_r(q, 1.0 / h), K::dw(q, 1.0 / h) / r,
                1e-12 * std::fabs(K::dw(q, 1.0 / h) / r) + 1e-14)
        << "q = " << q;
  }
  EXPECT_TRUE(std::isfinite(K::dw_over_r(0.0, 1.0 / h)));
  EXPECT_EQ(K::dw_over_r(K::radius + 0.1, 1.0 / h), 0.0);
}

TYPED_TEST(KernelTest, SmoothAtThePiecewiseJoints) {
  using K = TypeParam;
  for (double joint : {1.0, 2.0}) {
    if (joint >= K::radius) continue;
    const double e = 1e-9;
    EXPECT_NEAR(K::w(joint - e, 1.0), K::w(joint + e, 1.0), 1e-8) << "W at q = " << joint;
    EXPECT_NEAR(K::dw(joint - e, 1.0), K::dw(joint + e, 1.0), 1e-7) << "dW at q = " << joint;
  }
  EXPECT_NEAR(K::w(K::radius - 1e-9, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(K::dw(K::radius - 1e-9, 1.0), 0.0, 1e-10);
}

}  // namespace
}  // namespace ksph
