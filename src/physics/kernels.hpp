#pragma once
// SPH kernels W(r, h) = sigma_d / h^d * f(q), q = r / h, support q < radius.
// h is the smoothing length in Phantom's convention: the cubic M4 and the
// Wendland kernels reach to 2h, the quintic M6 to 3h. Wendland constants from
// Dehnen & Aly (2012), rescaled from support H = 2h. A new kernel: a struct
// here and one line in physics/kernel_dispatch.hpp.
#include "core/kokkos_compat.hpp"
#include "core/types.hpp"

namespace ksph {

namespace kernel_detail {
KOKKOS_FORCEINLINE_FUNCTION Real pow3(Real x) { return x * x * x; }
KOKKOS_FORCEINLINE_FUNCTION Real pow4(Real x) { return x * x * x * x; }
KOKKOS_FORCEINLINE_FUNCTION Real pow5(Real x) { return x * x * x * x * x; }
KOKKOS_FORCEINLINE_FUNCTION Real pos(Real x) { return x > Real(0) ? x : Real(0); }
constexpr double kPi = 3.14159265358979323846;
}  // namespace kernel_detail

// W, dW/dr and dW/dh from a shape f(q) and its normalisation sigma (CRTP).
template <class Shape, int Dim>
struct KernelBase {
  static constexpr int dim = Dim;
  KOKKOS_FORCEINLINE_FUNCTION static Real hpow(Real inv_h) {
    Real p = inv_h;
    for (int d = 1; d < Dim; ++d) p *= inv_h;
    return p;
  }
  // W(r, h) given q = r/h and 1/h
  KOKKOS_FORCEINLINE_FUNCTION static Real w(Real q, Real inv_h) {
    return Real(Shape::sigma) * hpow(inv_h) * Shape::f(q);
  }
  // dW/dr
  KOKKOS_FORCEINLINE_FUNCTION static Real dw(Real q, Real inv_h) {
    return Real(Shape::sigma) * hpow(inv_h) * inv_h * Shape::df(q);
  }
  // (1/r) dW/dr: the kernel gradient is this times dx. Wendland kernels give it
  // as a polynomial (no division in the pair loop), B-splines divide.
  KOKKOS_FORCEINLINE_FUNCTION static Real dw_over_r(Real q, Real inv_h) {
    return Real(Shape::sigma) * hpow(inv_h) * inv_h * inv_h * Shape::df_over_q(q);
  }
  // dW/dh = -(1/h) (d W + q dW/dq)
  KOKKOS_FORCEINLINE_FUNCTION static Real dw_dh(Real q, Real inv_h) {
    return -Real(Shape::sigma) * hpow(inv_h) * inv_h * (Real(Dim) * Shape::f(q) + q * Shape::df(q));
  }
};

// Cubic spline M4 (Monaghan & Lattanzio 1985); the seed report's kernel.
template <int Dim>
struct CubicSpline : KernelBase<CubicSpline<Dim>, Dim> {
  static constexpr const char* name = "cubic";
  static constexpr double radius = 2.0;
  static constexpr double sigma =
      Dim == 1 ? 2.0 / 3.0 : (Dim == 2 ? 10.0 / (7.0 * kernel_detail::kPi) : 1.0 / kernel_detail::kPi);
  KOKKOS_FORCEINLINE_FUNCTION static Real f(Real q) {
    using namespace kernel_detail;
    return Real(0.25) * pow3(pos(Real(2.0) - q)) - pow3(pos(Real(1.0) - q));
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df(Real q) {
    using namespace kernel_detail;
    const Real a = pos(Real(2) - q), b = pos(Real(1) - q);
    return -Real(0.75) * a * a + Real(3.0) * b * b;
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df_over_q(Real q) {  // -3 + 9/4 q inside q < 1
    using namespace kernel_detail;
    const Real a = pos(Real(2) - q);
    return q < Real(1) ? Real(-3) + Real(2.25) * q : Real(-0.75) * a * a / q;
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
  KOKKOS_FORCEINLINE_FUNCTION static Real f(Real q) {
    using namespace kernel_detail;
    return pow5(pos(Real(3.0) - q)) - Real(6.0) * pow5(pos(Real(2.0) - q)) +
           Real(15.0) * pow5(pos(Real(1.0) - q));
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df(Real q) {
    using namespace kernel_detail;
    return -Real(5.0) * pow4(pos(Real(3.0) - q)) + Real(30.0) * pow4(pos(Real(2.0) - q)) -
           Real(75.0) * pow4(pos(Real(1.0) - q));
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df_over_q(Real q) {  // df vanishes linearly at q = 0
    return q > Real(0) ? df(q) / q : Real(0);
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
  KOKKOS_FORCEINLINE_FUNCTION static Real f(Real q) {
    using namespace kernel_detail;
    const Real x = Real(0.5) * q, a = pos(Real(1) - x);
    if constexpr (Dim == 1)
      return pow3(a) * (Real(1.0) + Real(3.0) * x);
    else
      return pow4(a) * (Real(1.0) + Real(4.0) * x);
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df(Real q) {  // d f / d q
    using namespace kernel_detail;
    const Real x = Real(0.5) * q, a = pos(Real(1) - x);
    if constexpr (Dim == 1)
      return Real(0.5) * (-Real(12.0) * x * a * a);
    else
      return Real(0.5) * (-Real(20.0) * x * pow3(a));
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df_over_q(Real q) {  // x = q / 2 divides out
    using namespace kernel_detail;
    const Real a = pos(Real(1) - Real(0.5) * q);
    if constexpr (Dim == 1)
      return Real(-3) * a * a;
    else
      return Real(-5) * pow3(a);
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
  KOKKOS_FORCEINLINE_FUNCTION static Real f(Real q) {
    using namespace kernel_detail;
    const Real x = Real(0.5) * q, a = pos(Real(1) - x);
    if constexpr (Dim == 1)
      return pow5(a) * (Real(1.0) + Real(5.0) * x + Real(8.0) * x * x);
    else
      return pow3(a) * pow3(a) * (Real(1.0) + Real(6.0) * x + Real(35.0) / Real(3.0) * x * x);
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df(Real q) {
    using namespace kernel_detail;
    const Real x = Real(0.5) * q, a = pos(Real(1) - x);
    if constexpr (Dim == 1)
      return Real(0.5) * (-Real(14.0) * x * (Real(1.0) + Real(4.0) * x) * pow4(a));
    else
      return Real(0.5) * (-Real(56.0) / Real(3.0) * x * (Real(1.0) + Real(5.0) * x) * pow5(a));
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df_over_q(Real q) {  // x = q / 2 divides out
    using namespace kernel_detail;
    const Real x = Real(0.5) * q, a = pos(Real(1) - x);
    if constexpr (Dim == 1)
      return Real(-3.5) * (Real(1) + Real(4) * x) * pow4(a);
    else
      return Real(-14) / Real(3) * (Real(1) + Real(5) * x) * pow5(a);
  }
};

// Wendland C6: (1-x)^8 (1+8x+25x^2+32x^3) in 2D/3D, (1-x)^7 (1+7x+19x^2+21x^3) in 1D.
template <int Dim>
struct WendlandC6 : KernelBase<WendlandC6<Dim>, Dim> {
  static constexpr const char* name = "wendland_c6";
  static constexpr double radius = 2.0;
  static constexpr double sigma = Dim == 1 ? (55.0 / 32.0) / 2.0
                                           : (Dim == 2 ? (78.0 / (7.0 * kernel_detail::kPi)) / 4.0
                                                       : (1365.0 / (64.0 * kernel_detail::kPi)) / 8.0);
  KOKKOS_FORCEINLINE_FUNCTION static Real f(Real q) {
    using namespace kernel_detail;
    const Real x = Real(0.5) * q, a = pos(Real(1) - x), a2 = a * a, a4 = a2 * a2;
    if constexpr (Dim == 1)
      return a4 * pow3(a) * (Real(1) + x * (Real(7) + x * (Real(19) + Real(21) * x)));
    else
      return a4 * a4 * (Real(1) + x * (Real(8) + x * (Real(25) + Real(32) * x)));
  }
  KOKKOS_FORCEINLINE_FUNCTION static Real df(Real q) { return q * df_over_q(q); }
  KOKKOS_FORCEINLINE_FUNCTION static Real df_over_q(Real q) {  // (1/q) d f / d q; x = q / 2 divides out
    using namespace kernel_detail;
    const Real x = Real(0.5) * q, a = pos(Real(1) - x), a2 = a * a, a3 = a2 * a;
    if constexpr (Dim == 1)
      return Real(-1.5) * (Real(3) + x * (Real(18) + Real(35) * x)) * a3 * a3;
    else
      return Real(-5.5) * (Real(1) + x * (Real(7) + Real(16) * x)) * a3 * a3 * a;
  }
};

enum class KernelType { Cubic, Quintic, WendlandC2, WendlandC4, WendlandC6 };

}  // namespace ksph
