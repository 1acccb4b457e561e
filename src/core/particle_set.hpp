#pragma once
// ParticleSet: structure-of-arrays particle storage in Kokkos Views.
// One View per scalar attribute, one LayoutLeft View (a contiguous array per
// component) per vector attribute, a unique 64-bit id per particle. Attributes
// not in the FieldSet are never allocated. Views hold kViewPad zeroed entries
// past the last particle (see core/types.hpp); size() is the particle count.
// Slots can also be added in front (push_front), so that a rank's ghosts that
// sort before its own particles arrive there instead of moving every one of them.
#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/fields.hpp"
#include "core/types.hpp"

namespace ksph {

namespace detail {
// new a[s] = old a[perm[s]] for the slots s = slots(0 .. count-1) (slots empty:
// s = 0 .. count-1), through a scratch buffer of at least count 8-byte slots.
// The slots left out must be fixed points of perm: then {perm[s]} = {s}.
// A free function: nvcc forbids extended lambdas in private member functions.
template <class Space, class View>
void permute(const View& a, const IndexView<Space>& perm, const IndexView<Space>& slots, double* scratch,
             int count) {
  using T = typename View::non_const_value_type;
  static_assert(sizeof(T) <= sizeof(double), "scratch holds 8-byte values");
  Kokkos::View<T*, typename Space::memory_space, Kokkos::MemoryUnmanaged> tmp(reinterpret_cast<T*>(scratch),
                                                                              count);
  const bool listed = slots.extent(0) > 0;
  Kokkos::parallel_for(
      "ksph::reorder::gather", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { tmp(k) = a(perm(listed ? slots(k) : k)); });
  Kokkos::parallel_for(
      "ksph::reorder::copy_back", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { a(listed ? slots(k) : k) = tmp(k); });
}
// a[dst[k]] = a[src[k]] for k < count (no src is also a dst, so the order does not matter)
template <class Space, class View, class Dst, class Src>
void move_rows(const View& a, const Dst& dst, const Src& src, int count) {
  Kokkos::parallel_for(
      "ksph::move_rows", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { a(dst(k)) = a(src(k)); });
}
}  // namespace detail

template <int Dim, class Space = Kokkos::DefaultExecutionSpace>
class ParticleSet {
 public:
  static constexpr int dim = Dim;
  using execution_space = Space;
  using Scalars = ScalarView<Space>;
  using Vectors = VectorView<Dim, Space>;
  using Coords = CoordView<Dim, Space>;
  using Ids = IdView<Space>;

  ParticleSet() = default;
  ParticleSet(std::size_t n, const FieldSet& fields) : fields_(fields) { allocate(n); }

  std::size_t size() const { return n_; }
  const FieldSet& fields() const { return fields_; }
  bool has(Scalar f) const { return fields_.has(f); }
  bool has(Vector f) const { return fields_.has(f); }

  Scalars scalar(Scalar f) const {
    if (!has(f)) missing(kScalarNames[static_cast<int>(f)]);
    return scalars_[static_cast<int>(f)];
  }
  // Velocity, Acceleration (Real); the positions are position() (always double).
  Vectors vector(Vector f) const {
    if (f == Vector::Position) throw std::logic_error("ParticleSet: positions are position(), in double");
    if (!has(f)) missing(kVectorNames[static_cast<int>(f)]);
    return vectors_[static_cast<int>(f)];
  }
  Coords position() const { return position_; }
  Vectors velocity() const { return vector(Vector::Velocity); }
  Scalars mass() const { return scalar(Scalar::Mass); }
  Ids ids() const { return ids_; }

  // Bytes of particle storage per particle (what the run's FieldSet costs).
  std::size_t bytes_per_particle() const {
    return sizeof(ParticleId) + sizeof(Coord) * Dim +
           sizeof(Real) * (fields_.scalar_count() + Dim * (fields_.vector_count() - 1));
  }

  // Reorders every allocated attribute: new[k] = old[perm[k]]. perm must be a
  // permutation of 0..size()-1. Uses one scratch buffer, reused across calls.
  // moved (count slots): the slots k with perm[k] != k, if known (a cell list
  // after a substep: O(moved) per attribute, not O(size())).
  void reorder(const IndexView<Space>& perm, const IndexView<Space>& moved = IndexView<Space>(),
               int count = -1) {
    if (perm.extent(0) < n_) throw std::invalid_argument("ParticleSet::reorder: permutation too short");
    if (count < 0) count = static_cast<int>(n_);
    if (count == 0) return;
    if (count < static_cast<int>(n_) && moved.extent(0) < static_cast<std::size_t>(count))
      throw std::invalid_argument("ParticleSet::reorder: fewer moved slots than counted");
    const IndexView<Space> slots = count < static_cast<int>(n_) ? moved : IndexView<Space>();
    if (scratch_.extent(0) < static_cast<std::size_t>(count))
      scratch_ = Kokkos::View<double*, typename Space::memory_space>(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::scratch"), n_);
    const auto permute = [&](const auto& a) {
      detail::permute<Space>(a, perm, slots, scratch_.data(), count);
    };
    for (int f = 0; f < kScalarCount; ++f)
      if (fields_.has(static_cast<Scalar>(f))) permute(scalars_[f]);
    for (int d = 0; d < Dim; ++d) permute(Kokkos::subview(position_, Kokkos::ALL, d));
    for (int f = 0; f < kVectorCount; ++f)
      if (f != static_cast<int>(Vector::Position) && fields_.has(static_cast<Vector>(f)))
        for (int d = 0; d < Dim; ++d) permute(Kokkos::subview(vectors_[f], Kokkos::ALL, d));
    permute(ids_);
  }

  // Row dst(k) of every attribute takes row src(k), k < count (no src may also
  // be a dst): fills the holes left by particles that go, O(moved) instead of a
  // whole reorder (the next cell list sorts the particles by id anyway).
  template <class Dst, class Src>
  void move_rows(const Dst& dst, const Src& src, int count) {
    if (count <= 0) return;
    for (int f = 0; f < kScalarCount; ++f)
      if (fields_.has(static_cast<Scalar>(f))) detail::move_rows<Space>(scalars_[f], dst, src, count);
    for (int d = 0; d < Dim; ++d)
      detail::move_rows<Space>(Kokkos::subview(position_, Kokkos::ALL, d), dst, src, count);
    for (int f = 0; f < kVectorCount; ++f)
      if (f != static_cast<int>(Vector::Position) && fields_.has(static_cast<Vector>(f)))
        for (int d = 0; d < Dim; ++d)
          detail::move_rows<Space>(Kokkos::subview(vectors_[f], Kokkos::ALL, d), dst, src, count);
    detail::move_rows<Space>(ids_, dst, src, count);
  }

  // Room before the Views must grow (resize() or push_front() beyond it reallocates).
  std::size_t capacity() const { return extent_ >= kViewPad ? extent_ - kViewPad : 0; }
  // Slots push_front() can add without reallocating (beside capacity()).
  std::size_t front_room() const { return front_; }

  // g new slots 0..g-1 in front (their values unset): slot s becomes s + g and
  // keeps its memory, so no particle moves. A vector component's new slots
  // take the unused tail of the component before it. Reallocates (with room
  // for a quarter more) when the front room or the capacity is short.
  void push_front(std::size_t g) {
    if (g == 0) return;
    const std::size_t need = n_ + g;
    if (g > front_ || need > capacity()) regrow(need > capacity() ? need + need / 4 : capacity(), g + g / 4);
    front_ -= g;
    n_ += g;
    expose();
  }
  // Drops slots 0..g-1 (at most what push_front added since): slot s becomes s - g.
  void pop_front(std::size_t g) {
    if (g == 0) return;
    if (g > n_ || front_ + g > room_)
      throw std::logic_error("ParticleSet::pop_front: more slots than push_front added");
    front_ += g;
    n_ -= g;
    expose();
  }

  // Sets the particle count to n, keeping the first min(n, size()) particles;
  // the Views grow (to a quarter more than asked) only past their capacity.
  // The kViewPad entries past the last particle are zeroed again.
  void resize(std::size_t n) {
    if (n > capacity()) regrow(n + n / 4, front_);
    n_ = n;
    const std::pair<std::size_t, std::size_t> pad(n, n + kViewPad);
    for (int f = 0; f < kScalarCount; ++f)
      if (fields_.has(static_cast<Scalar>(f))) Kokkos::deep_copy(Kokkos::subview(scalars_[f], pad), Real(0));
    for (int d = 0; d < Dim; ++d) Kokkos::deep_copy(Kokkos::subview(position_, pad, d), Coord(0));
    for (int f = 0; f < kVectorCount; ++f)
      if (f != static_cast<int>(Vector::Position) && fields_.has(static_cast<Vector>(f)))
        for (int d = 0; d < Dim; ++d) Kokkos::deep_copy(Kokkos::subview(vectors_[f], pad, d), Real(0));
    Kokkos::deep_copy(Kokkos::subview(ids_, pad), ParticleId(0));
  }

  // Makes this a deep copy of `o`, allocating only when the fields or the storage's shape differ.
  void copy_from(const ParticleSet& o) {
    if (!(fields_ == o.fields_) || extent_ != o.extent_ || room_ != o.room_) {
      fields_ = o.fields_;
      allocate(o.capacity(), o.room_);
    }
    for (int f = 0; f < kScalarCount; ++f)
      if (fields_.has(static_cast<Scalar>(f))) Kokkos::deep_copy(scalar_store_[f], o.scalar_store_[f]);
    Kokkos::deep_copy(position_store_, o.position_store_);
    for (int f = 0; f < kVectorCount; ++f)
      if (f != static_cast<int>(Vector::Position) && fields_.has(static_cast<Vector>(f)))
        Kokkos::deep_copy(vector_store_[f], o.vector_store_[f]);
    Kokkos::deep_copy(id_store_, o.id_store_);
    n_ = o.n_;
    front_ = o.front_;
    expose();
  }

 private:
  [[noreturn]] static void missing(std::string_view name) {
    throw std::logic_error("ParticleSet: attribute '" + std::string(name) +
                           "' is used but was not allocated for this run");
  }

  // Storage: one buffer per attribute. Slot s of a scalar (or id) sits at
  // buffer index front_ + s, component d of a vector at front_ + d * extent_ + s:
  // the Views handed out start at front_ and are extent_ long, so moving
  // front_ down adds slots in front without moving any value. room_ (front_'s
  // largest value) extra entries keep the last component inside its buffer.
  void allocate(std::size_t n, std::size_t room = 0) {
    n_ = n;
    extent_ = padded(n);
    room_ = front_ = room;
    for (int f = 0; f < kScalarCount; ++f)
      scalar_store_[f] = fields_.has(static_cast<Scalar>(f))
                             ? Store<Real>(std::string(kScalarNames[f]), extent_ + room_)
                             : Store<Real>();
    position_store_ =
        Store<Coord>(std::string(kVectorNames[static_cast<int>(Vector::Position)]), Dim * extent_ + room_);
    for (int f = 0; f < kVectorCount; ++f)
      vector_store_[f] = f != static_cast<int>(Vector::Position) && fields_.has(static_cast<Vector>(f))
                             ? Store<Real>(std::string(kVectorNames[f]), Dim * extent_ + room_)
                             : Store<Real>();
    id_store_ = Store<ParticleId>("ParticleIDs", extent_ + room_);
    expose();
  }

  // The Views for the current front_ (a vector's View is unmanaged: its
  // buffer, kept here, owns the memory).
  void expose() {
    const std::pair<std::size_t, std::size_t> slots(front_, front_ + extent_);
    for (int f = 0; f < kScalarCount; ++f)
      scalars_[f] =
          scalar_store_[f].extent(0) ? Scalars(Kokkos::subview(scalar_store_[f], slots)) : Scalars();
    position_ = Coords(position_store_.data() + front_, extent_);
    for (int f = 0; f < kVectorCount; ++f)
      vectors_[f] =
          vector_store_[f].extent(0) ? Vectors(vector_store_[f].data() + front_, extent_) : Vectors();
    ids_ = Ids(Kokkos::subview(id_store_, slots));
  }

  // New storage for at least `n` slots and `ahead` free slots in front, with
  // slots 0..size()-1 copied (those push_front added can still be popped).
  void regrow(std::size_t n, std::size_t ahead) {
    ParticleSet bigger;
    bigger.fields_ = fields_;
    bigger.allocate(std::max(n, n_), ahead + (room_ - front_));
    bigger.front_ = ahead;
    bigger.expose();
    const std::pair<std::size_t, std::size_t> keep(0, n_);
    for (int f = 0; f < kScalarCount; ++f)
      if (fields_.has(static_cast<Scalar>(f)))
        Kokkos::deep_copy(Kokkos::subview(bigger.scalars_[f], keep), Kokkos::subview(scalars_[f], keep));
    for (int d = 0; d < Dim; ++d)
      Kokkos::deep_copy(Kokkos::subview(bigger.position_, keep, d), Kokkos::subview(position_, keep, d));
    for (int f = 0; f < kVectorCount; ++f)
      if (f != static_cast<int>(Vector::Position) && fields_.has(static_cast<Vector>(f)))
        for (int d = 0; d < Dim; ++d)
          Kokkos::deep_copy(Kokkos::subview(bigger.vectors_[f], keep, d),
                            Kokkos::subview(vectors_[f], keep, d));
    Kokkos::deep_copy(Kokkos::subview(bigger.ids_, keep), Kokkos::subview(ids_, keep));
    bigger.n_ = n_;
    bigger.scratch_ = scratch_;
    *this = bigger;
  }

  template <class T>
  using Store = Kokkos::View<T*, typename Space::memory_space>;

  std::size_t n_ = 0;
  std::size_t extent_ = 0, room_ = 0, front_ = 0;
  FieldSet fields_;
  std::array<Store<Real>, kScalarCount> scalar_store_;
  Store<Coord> position_store_;
  std::array<Store<Real>, kVectorCount> vector_store_;  // the Position slot stays empty
  Store<ParticleId> id_store_;
  std::array<Scalars, kScalarCount> scalars_;
  Coords position_;
  std::array<Vectors, kVectorCount> vectors_;
  Ids ids_;
  Kokkos::View<double*, typename Space::memory_space> scratch_;
};

}  // namespace ksph
