#pragma once
// Runtime kernel choice -> compile-time kernel type, once per run:
//   with_kernel<Dim>(type, [&](auto tag) { using K = typename decltype(tag)::type; ... });
// (host code only: no device lambda may be written inside the generic lambda)
#include <stdexcept>
#include <string>

#include "physics/kernels.hpp"

namespace ksph {

template <class K>
struct KernelTag {
  using type = K;
};

template <int Dim, class F>
decltype(auto) with_kernel(KernelType t, F&& f) {
  switch (t) {
    case KernelType::Cubic:
      return f(KernelTag<CubicSpline<Dim>>{});
    case KernelType::Quintic:
      return f(KernelTag<QuinticSpline<Dim>>{});
    case KernelType::WendlandC2:
      return f(KernelTag<WendlandC2<Dim>>{});
    case KernelType::WendlandC4:
      return f(KernelTag<WendlandC4<Dim>>{});
  }
  throw std::invalid_argument("unknown kernel type " + std::to_string(static_cast<int>(t)));
}

inline const char* kernel_name(KernelType t) {
  switch (t) {
    case KernelType::Cubic:
      return "cubic";
    case KernelType::Quintic:
      return "quintic";
    case KernelType::WendlandC2:
      return "wendland_c2";
    case KernelType::WendlandC4:
      return "wendland_c4";
  }
  return "?";
}

}  // namespace ksph
