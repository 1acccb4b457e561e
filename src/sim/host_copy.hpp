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

template <int Dim, class Space>
std::vector<double> host_component(const ParticleSet<Dim, Space>& ps, Vector f, int d) {
  auto h = Kokkos::create_mirror_view(ps.vector(f));
  Kokkos::deep_copy(h, ps.vector(f));
  std::vector<double> out(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) out[i] = h(i, d);
  return out;
}

template <int Dim, class Space>
std::vector<ParticleId> host_ids(const ParticleSet<Dim, Space>& ps) {
  auto h = Kokkos::create_mirror_view(ps.ids());
  Kokkos::deep_copy(h, ps.ids());
  return std::vector<ParticleId>(h.data(), h.data() + ps.size());
}

}  // namespace ksph
