#pragma once
#include <Kokkos_Core.hpp>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace ksph {

// Hydro attributes and pair arithmetic in Real; positions always in double.
#ifdef KSPH_SINGLE_PRECISION
using Real = float;
#else
using Real = double;
#endif
using Coord = double;
using ParticleId = std::uint64_t;

// Per-particle vector attribute: one contiguous array per component.
template <int Dim, class Space>
using VectorView = Kokkos::View<Real* [Dim], Kokkos::LayoutLeft, typename Space::memory_space>;
template <int Dim, class Space>
using CoordView = Kokkos::View<Coord* [Dim], Kokkos::LayoutLeft, typename Space::memory_space>;
template <class Space>
using ScalarView = Kokkos::View<Real*, typename Space::memory_space>;
template <class Space>
using IdView = Kokkos::View<ParticleId*, typename Space::memory_space>;
template <class Space>
using IndexView = Kokkos::View<int*, typename Space::memory_space>;

// Lanes of one 512-bit vector register.
inline constexpr int kSimdWidth = static_cast<int>(64 / sizeof(Real));
// The integer type of a vector loop's index: as wide as Real, or g++ sizes the
// vectors by the narrower type and needs two registers per value (and spills).
using LaneIndex = std::conditional_t<sizeof(Real) == 8, std::int64_t, std::int32_t>;
// Per-particle Views that neighbour loops read hold this many entries past the
// last particle, so a vector loop may round a window up to whole registers and
// mask the extra lanes instead of running a scalar remainder.
inline constexpr std::size_t kViewPad = 16;
static_assert(kViewPad >= static_cast<std::size_t>(kSimdWidth), "padding covers a register");
inline std::size_t padded(std::size_t n) { return n + kViewPad; }

}  // namespace ksph
