#pragma once
// SPH kernels W(r, h) = sigma_d / h^d * f(q), q = r / h, support q < radius.
// h is the smoothing length in Phantom's convention: the cubic M4 and the
// Wendland kernels reach to 2h, the quintic M6 to 3h. Wendland constants from
// Dehnen & Aly (2012), rescaled from support H = 2h.
#include "core/kokkos_compat.hpp"

namespace ksph {

namespace kernel_detail {
KOKKOS_INLINE_FUNCTION double pow3(double x) { return x * x * x; }
KOKKOS_INLINE_FUNCTION double pow4(double x) { return x * x * x * x; }
KOKKOS_INLINE_FUNCTION double pow5(double x) { return x * x * x * x * x; }
KOKKOS_INLINE_FUNCTION double pos(double x) { return x > 0.0 ? x : 0.0; }
constexpr double kPi = 3.14159265358979323846;
}  // namespace kernel_detail

// W, dW/dr and dW/dh from a shape f(q) and its normalisation sigma (CRTP).
template <class Shape, int Dim>
struct KernelBase {
  static constexpr int dim = Dim;
  KOKKOS_INLINE_FUNCTION static double hpow(double inv_h) {
    double p = inv_h;
    for (int d = 1; d < Dim; ++d) p *= inv_h;
    return p;
  }
  // W(r, h) given q = r/h and 1/h
  KOKKOS_INLINE_FUNCTION static double w(double q, double inv_h) {
    return Shape::sigma * hpow(inv_h) * Shape::f(q);
  }
  // dW/dr
  KOKKOS_INLINE_FUNCTION static double dw(double q, double inv_h) {
    return Shape::sigma * hpow(inv_h) * inv_h * Shape::df(q);
  }
  // dW/dh = -(1/h) (d W + q dW/dq)
  KOKKOS_INLINE_FUNCTION static double dw_dh(double q, double inv_h) {
    return -Shape::sigma * hpow(inv_h) * inv_h * (Dim * Shape::f(q) + q * Shape::df(q));
  }
};

// Cubic spline M4 (Monaghan & Lattanzio 1985); the seed report's kernel.
template <int Dim>
struct CubicSpline : KernelBase<CubicSpline<Dim>, Dim> {
  static constexpr const char* name = "cubic";
  static constexpr double radius = 2.0;
  static constexpr double sigma =
      Dim == 1 ? 2.0 / 3.0 : (Dim == 2 ? 10.0 / (7.0 * kernel_detail::kPi) : 1.0 / kernel_detail::kPi);
  KOKKOS_INLINE_FUNCTION static double f(double q) {
    using namespace kernel_detail;
    return 0.25 * pow3(pos(2.0 - q)) - pow3(pos(1.0 - q));
  }
  KOKKOS_INLINE_FUNCTION static double df(double q) {
    using namespace kernel_detail;
    const double a = pos(2.0 - q), b = pos(1.0 - q);
    return -0.75 * a * a + 3.0 * b * b;
  }
};

// Quintic spline M6 (Morris 1996).
template <int Dim>
struct QuinticSpline : KernelBase<QuinticSpline<Dim>, Dim> {
  static constexpr const char* name = "quintic";
  static constexpr double radius = 3.0;
  static constexpr double sigma =
      Dim == 1 ? 1.0 / 120.0
               : (Dim == 2 ? 7.0 / (478.0 * kernel_detail::kPi) : 1.0 / (120.0 * kernel_detail::kPi));
  KOKKOS_INLINE_FUNCTION static double f(double q) {
    using namespace kernel_detail;
    return pow5(pos(3.0 - q)) - 6.0 * pow5(pos(2.0 - q)) + 15.0 * pow5(pos(1.0 - q));
  }
  KOKKOS_INLINE_FUNCTION static double df(double q) {
    using namespace kernel_detail;
    return -5.0 * pow4(pos(3.0 - q)) + 30.0 * pow4(pos(2.0 - q)) - 75.0 * pow4(pos(1.0 - q));
  }
};

// Wendland C2: (1-x)^4 (1+4x) in 2D/3D, (1-x)^3 (1+3x) in 1D, x = q/2.
template <int Dim>
struct WendlandC2 : KernelBase<WendlandC2<Dim>, Dim> {
  static constexpr const char* name = "wendland_c2";
  static constexpr double radius = 2.0;
  // Dehnen & Aly's norm for support H = 2h, divided by 2^Dim
  static constexpr double sigma =
      Dim == 1 ? (5.0 / 4.0) / 2.0
               : (Dim == 2 ? (7.0 / kernel_detail::kPi) / 4.0 : (21.0 / (2.0 * kernel_detail::kPi)) / 8.0);
  KOKKOS_INLINE_FUNCTION static double f(double q) {
    using namespace kernel_detail;
    const double x = 0.5 * q, a = pos(1.0 - x);
    if constexpr (Dim == 1)
      return pow3(a) * (1.0 + 3.0 * x);
    else
      return pow4(a) * (1.0 + 4.0 * x);
  }
  KOKKOS_INLINE_FUNCTION static double df(double q) {  // d f / d q
    using namespace kernel_detail;
    const double x = 0.5 * q, a = pos(1.0 - x);
    if constexpr (Dim == 1)
      return 0.5 * (-12.0 * x * a * a);
    else
      return 0.5 * (-20.0 * x * pow3(a));
  }
};

// Wendland C4: (1-x)^6 (1+6x+35/3 x^2) in 2D/3D, (1-x)^5 (1+5x+8x^2) in 1D.
template <int Dim>
struct WendlandC4 : KernelBase<WendlandC4<Dim>, Dim> {
  static constexpr const char* name = "wendland_c4";
  static constexpr double radius = 2.0;
  static constexpr double sigma =
      Dim == 1 ? (3.0 / 2.0) / 2.0
               : (Dim == 2 ? (9.0 / kernel_detail::kPi) / 4.0 : (495.0 / (32.0 * kernel_detail::kPi)) / 8.0);
  KOKKOS_INLINE_FUNCTION static double f(double q) {
    using namespace kernel_detail;
    const double x = 0.5 * q, a = pos(1.0 - x);
    if constexpr (Dim == 1)
      return pow5(a) * (1.0 + 5.0 * x + 8.0 * x * x);
    else
      return pow3(a) * pow3(a) * (1.0 + 6.0 * x + 35.0 / 3.0 * x * x);
  }
  KOKKOS_INLINE_FUNCTION static double df(double q) {
    using namespace kernel_detail;
    const double x = 0.5 * q, a = pos(1.0 - x);
    if constexpr (Dim == 1)
      return 0.5 * (-14.0 * x * (1.0 + 4.0 * x) * pow4(a));
    else
      return 0.5 * (-56.0 / 3.0 * x * (1.0 + 5.0 * x) * pow5(a));
  }
};

enum class KernelType { Cubic, Quintic, WendlandC2, WendlandC4 };

}  // namespace ksph
