#pragma once
// A particle as one row of doubles, for messages between ranks: every
// attribute the ParticleSet allocated (scalars, position and vector
// components, the id's bits), so a particle that moves to another rank keeps
// its whole state, TimeBin and TimeStep included. Real converts to double and
// back exactly; the id is copied bit for bit.
#include <cstring>
#include <utility>

#include "core/particle_set.hpp"

namespace ksph {

template <class Space>
using RecordBuffer = Kokkos::View<double**, Kokkos::LayoutRight, typename Space::memory_space>;

namespace detail {
KOKKOS_INLINE_FUNCTION double id_bits(ParticleId v) {
  double d;
  memcpy(&d, &v, sizeof d);
  return d;
}
KOKKOS_INLINE_FUNCTION ParticleId bits_id(double d) {
  ParticleId v;
  memcpy(&v, &d, sizeof v);
  return v;
}
// buf(k, col) = a(idx(k)) for k < count
template <class Space, class View>
void pack_column(const View& a, const IndexView<Space>& idx, int count, const RecordBuffer<Space>& buf,
                 int col) {
  Kokkos::parallel_for(
      "ksph::records::pack", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { buf(k, col) = static_cast<double>(a(idx(k))); });
}
// a(at(k)) = buf(k, col) for k < count (at: the slots, or none for first + k)
template <class Space, class View>
void unpack_column(const View& a, const IndexView<Space>& at, int first, int count,
                   const RecordBuffer<Space>& buf, int col) {
  using T = typename View::non_const_value_type;
  const bool listed = at.extent(0) > 0;
  Kokkos::parallel_for(
      "ksph::records::unpack", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { a(listed ? at(k) : first + k) = static_cast<T>(buf(k, col)); });
}
template <class Space>
void pack_ids(const IdView<Space>& a, const IndexView<Space>& idx, int count, const RecordBuffer<Space>& buf,
              int col) {
  Kokkos::parallel_for(
      "ksph::records::pack_ids", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { buf(k, col) = id_bits(a(idx(k))); });
}
template <class Space>
void unpack_ids(const IdView<Space>& a, int first, int count, const RecordBuffer<Space>& buf, int col) {
  Kokkos::parallel_for(
      "ksph::records::unpack_ids", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { a(first + k) = bits_id(buf(k, col)); });
}
}  // namespace detail

template <int Dim, class Space>
struct ParticleRecords {
  using Particles = ParticleSet<Dim, Space>;

  // Doubles per particle.
  static int columns(const Particles& ps) {
    int c = 1 + Dim;  // id, position
    for (int f = 0; f < kScalarCount; ++f) c += ps.has(static_cast<Scalar>(f));
    for (int f = 0; f < kVectorCount; ++f)
      if (f != static_cast<int>(Vector::Position)) c += ps.has(static_cast<Vector>(f)) ? Dim : 0;
    return c;
  }

  // Rows 0..count-1 of buf from particles idx(0..count-1).
  static void pack(const Particles& ps, const IndexView<Space>& idx, int count,
                   const RecordBuffer<Space>& buf) {
    int col = 0;
    detail::pack_ids<Space>(ps.ids(), idx, count, buf, col++);
    for (int d = 0; d < Dim; ++d)
      detail::pack_column<Space>(Kokkos::subview(ps.position(), Kokkos::ALL, d), idx, count, buf, col++);
    for (int f = 0; f < kScalarCount; ++f)
      if (ps.has(static_cast<Scalar>(f)))
        detail::pack_column<Space>(ps.scalar(static_cast<Scalar>(f)), idx, count, buf, col++);
    for (int f = 0; f < kVectorCount; ++f)
      if (f != static_cast<int>(Vector::Position) && ps.has(static_cast<Vector>(f)))
        for (int d = 0; d < Dim; ++d)
          detail::pack_column<Space>(Kokkos::subview(ps.vector(static_cast<Vector>(f)), Kokkos::ALL, d), idx,
                                     count, buf, col++);
  }

  // Particles first..first+count-1 from rows 0..count-1 of buf (ps already holds them).
  static void unpack(const Particles& ps, const RecordBuffer<Space>& buf, int first, int count) {
    const IndexView<Space> none;
    int col = 0;
    detail::unpack_ids<Space>(ps.ids(), first, count, buf, col++);
    for (int d = 0; d < Dim; ++d)
      detail::unpack_column<Space>(Kokkos::subview(ps.position(), Kokkos::ALL, d), none, first, count, buf,
                                   col++);
    for (int f = 0; f < kScalarCount; ++f)
      if (ps.has(static_cast<Scalar>(f)))
        detail::unpack_column<Space>(ps.scalar(static_cast<Scalar>(f)), none, first, count, buf, col++);
    for (int f = 0; f < kVectorCount; ++f)
      if (f != static_cast<int>(Vector::Position) && ps.has(static_cast<Vector>(f)))
        for (int d = 0; d < Dim; ++d)
          detail::unpack_column<Space>(Kokkos::subview(ps.vector(static_cast<Vector>(f)), Kokkos::ALL, d),
                                       none, first, count, buf, col++);
  }
};

}  // namespace ksph
