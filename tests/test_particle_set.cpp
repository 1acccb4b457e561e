// ParticleSet's slots in front (src/core/particle_set.hpp): push_front adds
// slots before the particles without moving any of them (a rank's ghosts that
// sort first arrive there), pop_front drops them again, and every value, the
// zeroed padding and the storage's shape survive growth and copies.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "sim/host_copy.hpp"
#include "test_support.hpp"

using namespace ksph;

namespace {

using Space = Kokkos::DefaultExecutionSpace;
constexpr int kDim = 3;
constexpr int kN = 6;
using Particles = ParticleSet<kDim, Space>;

// Every value of slots first..first+count-1, attribute by attribute (ids as doubles).
std::vector<double> values(const Particles& ps, int first, int count) {
  std::vector<double> out;
  auto take = [&](const std::vector<double>& column) {
    out.insert(out.end(), column.begin() + first, column.begin() + first + count);
  };
  for (int f = 0; f < kScalarCount; ++f) take(host_scalar(ps, static_cast<Scalar>(f)));
  for (Vector w : {Vector::Position, Vector::Velocity, Vector::Acceleration})
    for (int d = 0; d < kDim; ++d) take(host_component(ps, w, d));
  const auto ids = host_ids(ps);
  for (int k = 0; k < count; ++k) out.push_back(static_cast<double>(ids[first + k]));
  return out;
}

// Whether the kViewPad entries past the last particle are zero in every attribute.
bool padding_is_zero(const Particles& ps) {
  const std::size_t n = ps.size();
  bool zero = true;
  for (int f = 0; f < kScalarCount; ++f) {
    const auto h = test::to_host(ps.scalar(static_cast<Scalar>(f)));
    for (std::size_t k = n; k < n + kViewPad; ++k) zero = zero && h(k) == Real(0);
  }
  const auto x = test::to_host(ps.position());
  const auto v = test::to_host(ps.velocity());
  const auto id = test::to_host(ps.ids());
  for (std::size_t k = n; k < n + kViewPad; ++k) {
    for (int d = 0; d < kDim; ++d) zero = zero && x(k, d) == 0.0 && v(k, d) == Real(0);
    zero = zero && id(k) == 0;
  }
  return zero;
}

}  // namespace

TEST(ParticleSet, SlotsPushedInFrontLeaveEveryParticleInPlace) {
  auto ps = test::filled_particles<kDim, Space>(kN);
  const auto original = values(ps, 0, kN);
  ps.push_front(3);  // no room yet: new storage, values copied
  ASSERT_EQ(ps.size(), static_cast<std::size_t>(kN + 3));
  EXPECT_EQ(values(ps, 3, kN), original);
  EXPECT_TRUE(padding_is_zero(ps));
  ps.pop_front(3);
  ASSERT_EQ(ps.size(), static_cast<std::size_t>(kN));
  EXPECT_EQ(values(ps, 0, kN), original);
  ASSERT_GE(ps.front_room(), 3u);

  // now within the room: slot s + 2 is the memory slot s had, in every attribute
  const Real* h = ps.scalar(Scalar::SmoothingLength).data();
  const Coord* x = ps.position().data();
  const Real* v = ps.velocity().data();
  const auto stride = ps.position().stride(1);
  const ParticleId* id = ps.ids().data();
  ps.push_front(2);
  EXPECT_EQ(ps.scalar(Scalar::SmoothingLength).data() + 2, h);
  EXPECT_EQ(ps.position().data() + 2, x);
  EXPECT_EQ(ps.velocity().data() + 2, v);
  EXPECT_EQ(ps.position().stride(1), stride);
  EXPECT_EQ(ps.ids().data() + 2, id);
  EXPECT_EQ(values(ps, 2, kN), original);
  EXPECT_TRUE(padding_is_zero(ps));
  ps.pop_front(2);
  EXPECT_EQ(ps.position().data(), x);
  EXPECT_EQ(values(ps, 0, kN), original);
  EXPECT_TRUE(padding_is_zero(ps));
}

TEST(ParticleSet, PushedSlotsSurviveGrowthAndCopies) {
  auto ps = test::filled_particles<kDim, Space>(kN);
  const auto original = values(ps, 0, kN);
  ps.push_front(4);
  const auto with_front = values(ps, 0, kN + 4);
  ps.resize(ps.capacity() + 10);  // past the capacity: new storage
  EXPECT_EQ(values(ps, 0, kN + 4), with_front);
  EXPECT_TRUE(padding_is_zero(ps));
  ps.resize(kN + 4);
  Particles copy;
  copy.copy_from(ps);
  EXPECT_EQ(values(copy, 0, kN + 4), with_front);
  for (Particles* p : {&ps, &copy}) {
    p->pop_front(4);  // the pushed slots can still be dropped
    ASSERT_EQ(p->size(), static_cast<std::size_t>(kN));
    EXPECT_EQ(values(*p, 0, kN), original);
    EXPECT_TRUE(padding_is_zero(*p));
  }
}

TEST(ParticleSet, PoppingMoreThanWasPushedThrows) {
  auto ps = test::filled_particles<kDim, Space>(kN);
  EXPECT_THROW(ps.pop_front(1), std::logic_error);
  ps.push_front(2);
  EXPECT_THROW(ps.pop_front(3), std::logic_error);
  ps.pop_front(2);
  EXPECT_EQ(ps.size(), static_cast<std::size_t>(kN));
}

TEST(ParticleSet, RowMovesAndReordersWorkOnPushedSlots) {
  auto ps = test::filled_particles<kDim, Space>(kN);
  const auto original = values(ps, 0, kN);
  ps.push_front(kN);
  // the pushed slots 0..kN-1 take slots 2kN-1..kN (the particles reversed) ...
  IndexView<Space> dst("dst", kN), src("src", kN), perm("perm", 2 * kN);
  Kokkos::parallel_for(
      Kokkos::RangePolicy<Space>(0, 2 * kN), KOKKOS_LAMBDA(int k) {
        if (k < kN) {
          dst(k) = k;
          src(k) = 2 * kN - 1 - k;
        }
        perm(k) = (k + kN) % (2 * kN);  // ... and a reorder swaps the halves
      });
  ps.move_rows(dst, src, kN);
  const auto reversed = values(ps, 0, kN);
  ASSERT_NE(reversed, original);
  EXPECT_EQ(values(ps, kN, kN), original);
  ps.reorder(perm);
  EXPECT_EQ(values(ps, 0, kN), original);
  EXPECT_EQ(values(ps, kN, kN), reversed);
  EXPECT_TRUE(padding_is_zero(ps));
}
