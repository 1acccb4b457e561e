#pragma once
// Shared helpers for the tests: the enabled execution spaces, particle setup
// from host arrays, and a host copy of device data.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <array>
#include <random>
#include <vector>

#include "core/particle_set.hpp"

namespace ksph::test {

template <class S, int D>
struct Config {
  using space = S;
  static constexpr int dim = D;
};

// Every enabled execution space among Serial, OpenMP and CUDA, each once.
#define KSPH_S(D) Config<Kokkos::Serial, D>
#define KSPH_O(D) Config<Kokkos::OpenMP, D>
#define KSPH_C(D) Config<Kokkos::Cuda, D>
#if defined(KOKKOS_ENABLE_SERIAL) && defined(KOKKOS_ENABLE_OPENMP) && defined(KOKKOS_ENABLE_CUDA)
#define KSPH_SPACE_CONFIGS(D) KSPH_S(D), KSPH_O(D), KSPH_C(D)
#elif defined(KOKKOS_ENABLE_SERIAL) && defined(KOKKOS_ENABLE_OPENMP)
#define KSPH_SPACE_CONFIGS(D) KSPH_S(D), KSPH_O(D)
#elif defined(KOKKOS_ENABLE_SERIAL) && defined(KOKKOS_ENABLE_CUDA)
#define KSPH_SPACE_CONFIGS(D) KSPH_S(D), KSPH_C(D)
#elif defined(KOKKOS_ENABLE_OPENMP) && defined(KOKKOS_ENABLE_CUDA)
#define KSPH_SPACE_CONFIGS(D) KSPH_O(D), KSPH_C(D)
#elif defined(KOKKOS_ENABLE_SERIAL)
#define KSPH_SPACE_CONFIGS(D) KSPH_S(D)
#elif defined(KOKKOS_ENABLE_OPENMP)
#define KSPH_SPACE_CONFIGS(D) KSPH_O(D)
#elif defined(KOKKOS_ENABLE_CUDA)
#define KSPH_SPACE_CONFIGS(D) KSPH_C(D)
#else
#define KSPH_SPACE_CONFIGS(D) Config<Kokkos::DefaultExecutionSpace, D>
#endif

// Every enabled space in 1, 2 and 3 dimensions.
using AllConfigs = ::testing::Types<KSPH_SPACE_CONFIGS(1), KSPH_SPACE_CONFIGS(2), KSPH_SPACE_CONFIGS(3)>;

struct ConfigName {
  template <class C>
  static std::string GetName(int) {
    std::string s = C::space::name();
    return s + "_" + std::to_string(C::dim) + "D";
  }
};

template <int Dim>
using Points = std::vector<std::array<double, Dim>>;

template <int Dim>
Points<Dim> random_points(std::size_t n, const std::array<double, Dim>& lo, const std::array<double, Dim>& hi,
                          unsigned seed) {
  std::mt19937_64 rng(seed);
  Points<Dim> p(n);
  for (auto& q : p)
    for (int d = 0; d < Dim; ++d) q[d] = std::uniform_real_distribution<double>(lo[d], hi[d])(rng);
  return p;
}

// A ParticleSet holding the points, ids 0..n-1 (or shuffled ids when asked).
template <int Dim, class Space>
ParticleSet<Dim, Space> make_particles(const Points<Dim>& pts, FieldSet fields = {}) {
  ParticleSet<Dim, Space> ps(pts.size(), fields);
  auto x = Kokkos::create_mirror_view(ps.position());
  auto id = Kokkos::create_mirror_view(ps.ids());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (int d = 0; d < Dim; ++d) x(i, d) = pts[i][d];
    id(i) = 1000 + 7 * i;  // not the index, so a lost id shows
  }
  Kokkos::deep_copy(ps.position(), x);
  Kokkos::deep_copy(ps.ids(), id);
  return ps;
}

// n particles with every attribute ksph knows, each particle's values distinct.
template <int Dim, class Space>
ParticleSet<Dim, Space> filled_particles(int n) {
  FieldSet fields;
  for (int f = 0; f < kScalarCount; ++f) fields.add(static_cast<Scalar>(f));
  for (int f = 0; f < kVectorCount; ++f) fields.add(static_cast<Vector>(f));
  Points<Dim> pts(n);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < Dim; ++d) pts[i][d] = 0.1 * d + 0.1 * i;
  auto ps = make_particles<Dim, Space>(pts, fields);
  for (int f = 0; f < kScalarCount; ++f) {
    auto v = Kokkos::create_mirror_view(ps.scalar(static_cast<Scalar>(f)));
    for (int i = 0; i < n; ++i) v(i) = static_cast<Real>(1 + f + 0.25 * i);
    Kokkos::deep_copy(ps.scalar(static_cast<Scalar>(f)), v);
  }
  for (Vector w : {Vector::Velocity, Vector::Acceleration}) {
    auto v = Kokkos::create_mirror_view(ps.vector(w));
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < Dim; ++d) v(i, d) = static_cast<Real>(-1 - static_cast<int>(w) - d - 0.5 * i);
    Kokkos::deep_copy(ps.vector(w), v);
  }
  return ps;
}

template <class View>
auto to_host(const View& v) {
  auto h = Kokkos::create_mirror_view(v);
  Kokkos::deep_copy(h, v);
  return h;
}

}  // namespace ksph::test
