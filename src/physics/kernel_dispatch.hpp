#pragma once
// Runtime kernel choice -> compile-time kernel type, once per run:
//   with_kernel<Dim>(type, [&](auto tag) { using K = typename decltype(tag)::type; ... });
// (host code only: no device lambda may be written inside the generic lambda)
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics/kernels.hpp"

namespace ksph {

template <class K>
struct KernelTag {
  using type = K;
};

// The registry: one line per kernel (its scene name is the type's `name`).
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
    case KernelType::WendlandC6:
      return f(KernelTag<WendlandC6<Dim>>{});
  }
  throw std::invalid_argument("unknown kernel type " + std::to_string(static_cast<int>(t)));
}

inline constexpr KernelType kAllKernels[] = {KernelType::Cubic, KernelType::Quintic, KernelType::WendlandC2,
                                             KernelType::WendlandC4, KernelType::WendlandC6};

inline const char* kernel_name(KernelType t) {
  return with_kernel<1>(t, [](auto tag) { return decltype(tag)::type::name; });
}

// The scene names of every kernel, and the kernel of a name (nullopt: none).
inline std::vector<std::string> kernel_names() {
  std::vector<std::string> names;
  for (KernelType t : kAllKernels) names.push_back(kernel_name(t));
  return names;
}
inline std::optional<KernelType> kernel_of_name(const std::string& name) {
  for (KernelType t : kAllKernels)
    if (name == kernel_name(t)) return t;
  return std::nullopt;
}

}  // namespace ksph
