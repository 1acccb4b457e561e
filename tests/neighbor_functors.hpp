#pragma once
// Pair functors (the reference loop's scalar contract, for_each_candidate) that
// turn the windows into explicit neighbour lists (CSR), so tests can compare
// them against brute force. A neighbour is (id, mirror
// bits): mirror ghosts across walls count, the particle itself does not.
#include "core/types.hpp"
#include "neighbors/neighbor_loop.hpp"

namespace ksph::test {

template <int Dim, class Space>
struct CountNeighbors {
  using value_type = int;
  double r2cut;
  IndexView<Space> count;
  KOKKOS_INLINE_FUNCTION void interact(int i, int j, const double (&)[Dim], double r2, int mirror,
                                       int& acc) const {
    if ((j != i || mirror) && r2 < r2cut) ++acc;
  }
  KOKKOS_INLINE_FUNCTION void finish(int i, const int& acc) const { count(i) = acc; }
};

template <int Dim, class Space>
struct ListNeighbors {
  using value_type = int;
  double r2cut;
  IndexView<Space> start;
  IdView<Space> ids;
  IdView<Space> nbr_id;
  IndexView<Space> nbr_mirror;
  ScalarView<Space> nbr_dist;
  KOKKOS_INLINE_FUNCTION void interact(int i, int j, const double (&)[Dim], double r2, int mirror,
                                       int& acc) const {
    if ((j != i || mirror) && r2 < r2cut) {
      nbr_id(start(i) + acc) = ids(j);
      nbr_mirror(start(i) + acc) = mirror;
      nbr_dist(start(i) + acc) = math::sqrt(r2);
      ++acc;
    }
  }
  KOKKOS_INLINE_FUNCTION void finish(int, const int&) const {}
};

}  // namespace ksph::test
