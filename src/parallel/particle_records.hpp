#pragma once
// A particle as one row of doubles, for messages between ranks: every
// attribute the ParticleSet allocated (scalars, position and vector
// components, the id's bits), so a particle that moves to another rank keeps
// its whole state, TimeBin and TimeStep included; or, for a ghost, only the
// attributes its neighbours read before a refresh brings the rest. Real converts to double and
// back exactly; the id is copied bit for bit.
#include <cstring>
#include <limits>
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
// Several contiguous columns in one kernel (a refresh's fields side by side).
inline constexpr int kFusedColumns = 8;
template <class T>
struct ColumnPointers {
  T* p[kFusedColumns];
  int n;
};
// buf(k, col + c) = p[c][idx(k)] for k < count
template <class Space, class T>
void pack_columns(const ColumnPointers<T>& c, const IndexView<Space>& idx, int count,
                  const RecordBuffer<Space>& buf, int col) {
  Kokkos::parallel_for(
      "ksph::records::pack_columns", Kokkos::RangePolicy<Space>(0, count), KOKKOS_LAMBDA(int k) {
        const int i = idx(k);
        for (int r = 0; r < c.n; ++r) buf(k, col + r) = static_cast<double>(c.p[r][i]);
      });
}
// p[c][at(k)] = buf(k, col + c) for k < count
template <class Space, class T>
void unpack_columns(const ColumnPointers<T>& c, const IndexView<Space>& at, int count,
                    const RecordBuffer<Space>& buf, int col) {
  Kokkos::parallel_for(
      "ksph::records::unpack_columns", Kokkos::RangePolicy<Space>(0, count), KOKKOS_LAMBDA(int k) {
        const int i = at(k);
        for (int r = 0; r < c.n; ++r) c.p[r][i] = static_cast<T>(buf(k, col + r));
      });
}
}  // namespace detail

template <int Dim, class Space>
struct ParticleRecords {
  using Particles = ParticleSet<Dim, Space>;

  // Doubles per particle: id, position, and every allocated attribute of `sent`
  // (all of them when sent is null).
  static int columns(const Particles& ps, const FieldSet* sent = nullptr) {
    return columns_of(ps, sent).width();
  }

  // The attributes a record carries as pointers to their values, in record
  // order (a component of a LayoutLeft vector is contiguous), so that one
  // kernel moves whole rows: a kernel per column wrote one value into every
  // row's cache line and went through the buffer once per column. `left`: the
  // allocated attributes a record leaves out.
  struct Columns {
    static constexpr int kMaxReal = kScalarCount + kVectorCount * Dim;
    ParticleId* ids;
    Coord* coord[Dim];
    Real* real[kMaxReal];
    Real* left[kMaxReal];
    int n_real, n_left;
    int width() const { return 1 + Dim + n_real; }
  };
  static Columns columns_of(const Particles& ps, const FieldSet* sent = nullptr) {
    Columns c{};
    c.ids = ps.ids().data();
    for (int d = 0; d < Dim; ++d) c.coord[d] = ps.position().data() + d * ps.position().stride(1);
    auto add = [&](Real* p, bool in) { (in ? c.real[c.n_real++] : c.left[c.n_left++]) = p; };
    for (int f = 0; f < kScalarCount; ++f) {
      const auto s = static_cast<Scalar>(f);
      if (ps.has(s)) add(ps.scalar(s).data(), !sent || sent->has(s));
    }
    for (int f = 0; f < kVectorCount; ++f) {
      const auto w = static_cast<Vector>(f);
      if (w != Vector::Position && ps.has(w)) {
        const auto v = ps.vector(w);
        for (int d = 0; d < Dim; ++d) add(v.data() + d * v.stride(1), !sent || sent->has(w));
      }
    }
    return c;
  }

  // Rows 0..count-1 of buf from particles idx(0..count-1).
  static void pack(const Particles& ps, const IndexView<Space>& idx, int count,
                   const RecordBuffer<Space>& buf, const FieldSet* sent = nullptr) {
    const Columns c = columns_of(ps, sent);
    Kokkos::parallel_for(
        "ksph::records::pack", Kokkos::RangePolicy<Space>(0, count), KOKKOS_LAMBDA(int k) {
          const int i = idx(k);
          buf(k, 0) = detail::id_bits(c.ids[i]);
          for (int d = 0; d < Dim; ++d) buf(k, 1 + d) = c.coord[d][i];
          for (int r = 0; r < c.n_real; ++r) buf(k, 1 + Dim + r) = static_cast<double>(c.real[r][i]);
        });
  }

  // Particles first..first+count-1 (or at(0..count-1) where given) from rows
  // 0..count-1 of buf (ps already holds them). The attributes the records left
  // out become NaN: whatever reads one of them gives NaN, not a value left over
  // from another particle.
  static void unpack(const Particles& ps, const RecordBuffer<Space>& buf, int first, int count,
                     const FieldSet* sent = nullptr, const IndexView<Space>& at = IndexView<Space>()) {
    const Columns c = columns_of(ps, sent);
    const Real nan = std::numeric_limits<Real>::quiet_NaN();
    const bool listed = at.extent(0) > 0;
    Kokkos::parallel_for(
        "ksph::records::unpack", Kokkos::RangePolicy<Space>(0, count), KOKKOS_LAMBDA(int k) {
          const int i = listed ? at(k) : first + k;
          c.ids[i] = detail::bits_id(buf(k, 0));
          for (int d = 0; d < Dim; ++d) c.coord[d][i] = buf(k, 1 + d);
          for (int r = 0; r < c.n_real; ++r) c.real[r][i] = static_cast<Real>(buf(k, 1 + Dim + r));
          for (int r = 0; r < c.n_left; ++r) c.left[r][i] = nan;
        });
  }
};

}  // namespace ksph
