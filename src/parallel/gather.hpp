#pragma once
// Every rank's particles on rank 0 (rank order, each rank's in its slot
// order), for output and checks; the other ranks get an empty set.
#include <numeric>
#include <vector>

#include "parallel/comm.hpp"
#include "parallel/particle_records.hpp"

namespace ksph {

template <int Dim, class Space>
ParticleSet<Dim, Space> gather_on_root(const Comm& comm, const ParticleSet<Dim, Space>& ps) {
  using Records = ParticleRecords<Dim, Space>;
  const int n = static_cast<int>(ps.size()), cols = Records::columns(ps);
  IndexView<Space> idx(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::gather::idx"), std::max(1, n));
  Kokkos::parallel_for(
      "ksph::gather::iota", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) { idx(i) = i; });
  RecordBuffer<Space> out(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::gather::out"),
                          std::max(1, n), cols);
  Records::pack(ps, idx, n, out);
  auto ho = Kokkos::create_mirror_view(out);
  Kokkos::deep_copy(ho, out);
  std::vector<double> all;
  std::vector<long> counts;
  comm.gather(ho.data(), static_cast<long>(n) * cols, all, counts);
  if (!comm.root()) return ParticleSet<Dim, Space>(0, ps.fields());
  const long total = static_cast<long>(all.size()) / cols;
  ParticleSet<Dim, Space> g(total, ps.fields());
  RecordBuffer<Space> in(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::gather::in"),
                         std::max(1L, total), cols);
  auto hi = Kokkos::create_mirror_view(in);
  std::copy(all.begin(), all.end(), hi.data());
  Kokkos::deep_copy(in, hi);
  Records::unpack(g, in, 0, static_cast<int>(total));
  return g;
}

}  // namespace ksph
