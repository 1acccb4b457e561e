#pragma once
#include <Kokkos_Core.hpp>
#include <cstdint>

namespace ksph {

using Real = double;
using ParticleId = std::uint64_t;

// Per-particle vector attribute: one contiguous array per component.
template <int Dim, class Space>
using VectorView = Kokkos::View<Real* [Dim], Kokkos::LayoutLeft, typename Space::memory_space>;
template <class Space>
using ScalarView = Kokkos::View<Real*, typename Space::memory_space>;
template <class Space>
using IdView = Kokkos::View<ParticleId*, typename Space::memory_space>;
template <class Space>
using IndexView = Kokkos::View<int*, typename Space::memory_space>;

}  // namespace ksph
