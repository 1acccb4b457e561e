#pragma once
// Host copies of particle attributes (mirror + deep_copy), for analysis and I/O.
#include <vector>

#include "core/particle_set.hpp"

namespace ksph {

template <int Dim, class Space>
std::vector<double> host_scalar(const ParticleSet<Dim, Space>& ps, Scalar f) {
  auto h = Kokkos::create_mirror_view(ps.scalar(f));
  Kokkos::deep_copy(h, ps.scalar(f));
  return std::vector<double>(h.data(), h.data() + ps.size());
}

namespace detail {
template <class View>
std::vector<double> host_column(const View& v, std::size_t n, int d) {
  auto h = Kokkos::create_mirror_view(v);
  Kokkos::deep_copy(h, v);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = h(i, d);
  return out;
}
}  // namespace detail

// Component d of a vector attribute (positions included), in double.
template <int Dim, class Space>
std::vector<double> host_component(const ParticleSet<Dim, Space>& ps, Vector f, int d) {
  return f == Vector::Position ? detail::host_column(ps.position(), ps.size(), d)
                               : detail::host_column(ps.vector(f), ps.size(), d);
}

// Writes host values (ps.size() of them) into component d of a vector attribute.
template <int Dim, class Space>
void set_component(const ParticleSet<Dim, Space>& ps, Vector f, int d, const std::vector<double>& values) {
  auto put = [&](const auto& v) {
    auto h = Kokkos::create_mirror_view(v);
    Kokkos::deep_copy(h, v);
    for (std::size_t i = 0; i < ps.size(); ++i) h(i, d) = values[i];
    Kokkos::deep_copy(v, h);
  };
  if (f == Vector::Position)
    put(ps.position());
  else
    put(ps.vector(f));
}

template <int Dim, class Space>
std::vector<ParticleId> host_ids(const ParticleSet<Dim, Space>& ps) {
  auto h = Kokkos::create_mirror_view(ps.ids());
  Kokkos::deep_copy(h, ps.ids());
  return std::vector<ParticleId>(h.data(), h.data() + ps.size());
}

}  // namespace ksph
