// The power-of-two timeline of individual steps (sim/block_timeline.hpp): the
// bin arithmetic, the block length, and the active set (due particles plus
// the neighbours the limiter wakes) against an O(N^2) brute force.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "sim/block_timeline.hpp"
#include "test_support.hpp"

namespace ksph::test {
namespace {

// The slots of an active set, on the host (a free function with a spelled-out
// return type: nvcc allows no device lambda inside a test body, nor in a
// function whose return type is deduced).
template <class S>
typename IndexView<S>::HostMirror active_slots(const ActiveSet<S>& a) {
  IndexView<S> list("list", std::max(1, a.count));
  Kokkos::parallel_for(
      Kokkos::RangePolicy<S>(0, a.count), KOKKOS_LAMBDA(int k) { list(k) = a(k); });
  return to_host(list);
}

TEST(TimeBins, AlignedBinIsTheLongestStepStartingThere) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 10000; ++k) {
    const Tick t = 1 + static_cast<Tick>(rng() % static_cast<std::uint64_t>(kBlockTicks));
    const int b = aligned_bin(t);
    ASSERT_EQ(t % bin_ticks(b), 0) << t;
    if (b > 0) ASSERT_NE(t % bin_ticks(b - 1), 0) << t;
  }
  EXPECT_EQ(aligned_bin(kBlockTicks), 0);
  EXPECT_EQ(aligned_bin(1), kMaxBin);
}

TEST(TimeBins, AStepEndsWhereTheTickIsAMultipleOfItsLength) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 10000; ++k) {
    // half the ticks aligned to a random bin, so both answers occur often
    Tick t = 1 + static_cast<Tick>(rng() % static_cast<std::uint64_t>(kBlockTicks));
    if (k % 2)
      t = std::max<Tick>(bin_ticks(static_cast<int>(rng() % (kMaxBin + 1))), t & ~(bin_ticks(20) - 1));
    const int b = static_cast<int>(rng() % (kMaxBin + 1));
    ASSERT_EQ(ends_step(t, b), t % bin_ticks(b) == 0) << t << " " << b;
  }
  EXPECT_TRUE(ends_step(kBlockTicks, 0));
  EXPECT_FALSE(ends_step(kBlockTicks / 2, 0));
  EXPECT_TRUE(ends_step(1, kMaxBin));
}

TEST(TimeBins, BinForStepIsTheLongestStepNotAboveDt) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-12.0, 1.0);
  for (int k = 0; k < 10000; ++k) {
    const double block = 0.37, dt = block * std::pow(10.0, U(rng));
    const int b = bin_for_step(block, dt);
    ASSERT_LE(std::ldexp(block, -b), dt);
    if (b > 0) ASSERT_GT(std::ldexp(block, -(b - 1)), dt);
  }
  EXPECT_EQ(bin_for_step(1.0, 0.25), 2);  // exactly on a power of two: that bin
  EXPECT_EQ(bin_for_step(1.0, 5.0), 0);
  EXPECT_EQ(bin_for_step(1.0, 1e-300), kMaxBin + 1);  // too short for any bin
}

TEST(TimeBins, StepStartIsTheLastAlignedTickBefore) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 10000; ++k) {
    const Tick now = 1 + static_cast<Tick>(rng() % static_cast<std::uint64_t>(kBlockTicks));
    const int b = static_cast<int>(rng() % (kMaxBin + 1));
    const Tick s = step_start(now, b);
    ASSERT_EQ(s % bin_ticks(b), 0);
    ASSERT_LT(s, now);
    ASSERT_LE(now - s, bin_ticks(b));
  }
}

TEST(TimeBins, BlockLengthIsThePowerOfTwoMultipleOfTheShortestStep) {
  // the shortest particle lands on its own step exactly
  const double b = block_length(1e-3, 1.0, 10.0);
  EXPECT_EQ(b, std::ldexp(1e-3, 9));               // 0.512 <= 1.0 < 1.024
  EXPECT_EQ(block_length(1e-3, 1.0, 0.7), 0.7);    // less than two blocks left: all of it
  EXPECT_EQ(block_length(2.0, 3.0, 0.5), 0.5);     // the shortest step is beyond the target
  EXPECT_EQ(block_length(1e-3, 1e-3, 1.0), 1e-3);  // every particle alike: the global step
  EXPECT_EQ(block_length(1e-30, 1.0, 1.0), std::ldexp(1e-30, kMaxBin));  // at most 2^40 shortest steps
}

template <class C>
class ActiveSetOfBins : public ::testing::Test {};
TYPED_TEST_SUITE(ActiveSetOfBins, AllConfigs, ConfigName);

// Random particles, random h; at a tick where some bins end a step, the active
// set must be exactly the due particles and every particle within the support
// of a due particle whose bin exceeds its own by more than the limiter's gap
// (1, 2, 3: step ratios 2, 4, 8); with the limiter off, the due ones only.
// Random bins in a periodic box, or bins rising along x (fronts: most due
// particles have no one to wake, and the wake pass skips their windows by the
// chunks' smallest bins) in a box with walls (mirror images across them).
template <int D, class S>
void check_active_set(bool front) {
  const int n = D == 1 ? 300 : 600;
  Box<D> box;
  for (int d = 0; d < D; ++d)
    box.lo[d] = 0.0, box.extent[d] = 1.0, box.periodic[d] = !front, box.wall[d] = front;
  std::array<double, D> lo{}, hi{};
  hi.fill(1.0);
  const auto pts = random_points<D>(n, lo, hi, 11);
  std::mt19937_64 rng(13);
  std::vector<double> h(n);
  std::vector<int> bin(n);
  const double base = D == 1 ? 0.01 : (D == 2 ? 0.03 : 0.07);
  for (int i = 0; i < n; ++i) {
    h[i] = base * (0.5 + std::uniform_real_distribution<double>(0.0, 1.0)(rng));
    // a front: bins rising along x by one per 0.6 of a mean support (then back to 0)
    bin[i] = front ? static_cast<int>(pts[i][0] / (1.2 * base)) % 9 : static_cast<int>(rng() % 9);
  }
  const Tick next = 3 * bin_ticks(6);  // bins 6, 7, 8 end a step here
  const double R = 2.0;                // the kernel's support in units of h
  auto ps = make_particles<D, S>(pts, FieldSet().add(Scalar::SmoothingLength).add(Scalar::TimeBin));
  {
    auto hh = Kokkos::create_mirror_view(ps.scalar(Scalar::SmoothingLength));
    auto hb = Kokkos::create_mirror_view(ps.scalar(Scalar::TimeBin));
    for (int i = 0; i < n; ++i) hh(i) = static_cast<Real>(h[i]), hb(i) = static_cast<Real>(bin[i]);
    Kokkos::deep_copy(ps.scalar(Scalar::SmoothingLength), hh);
    Kokkos::deep_copy(ps.scalar(Scalar::TimeBin), hb);
  }
  CellList<D, S> cells;
  cells.build(make_cell_grid(box, R * base, ps.size()), ps.position(), ps.size());
  ps.reorder(cells.permutation());
  cells.mark_reordered();

  // brute force, by id (make_particles: id 1000 + 7 i): the neighbours woken
  // when a due particle's neighbour may lie `gap` bins above it
  std::set<ParticleId> due;
  for (int i = 0; i < n; ++i)
    if (next % bin_ticks(bin[i]) == 0) due.insert(1000 + 7 * i);
  auto woken_by = [&](int gap) {
    std::set<ParticleId> woken;
    for (int j = 0; j < n; ++j) {
      if (next % bin_ticks(bin[j]) == 0) continue;
      int wake = -1;
      for (int i = 0; i < n; ++i) {
        if (next % bin_ticks(bin[i]) != 0) continue;
        double r2 = 0;
        for (int d = 0; d < D; ++d) {
          double dx = pts[i][d] - pts[j][d];
          if (!front) dx -= std::round(dx);  // walls: a mirror image is never nearer
          r2 += dx * dx;
        }
        if (r2 < R * R * h[i] * h[i]) wake = std::max(wake, bin[i] - gap);
      }
      if (wake > bin[j]) woken.insert(1000 + 7 * j);
    }
    return woken;
  };
  ASSERT_GT(due.size(), 0u);
  // gap 0: no limiter; 1, 2, 3: step ratios 2, 4 (the default), 8
  std::size_t woken_before = 0;
  for (int gap : {3, 2, 1, 0}) {
    const std::set<ParticleId> woken = gap > 0 ? woken_by(gap) : std::set<ParticleId>{};
    if (gap > 0 && (!front || gap == 1)) {
      EXPECT_GT(woken.size(), woken_before) << "a smaller ratio wakes more (gap " << gap << ")";
      woken_before = woken.size();
    }
    BlockTimeline<D, S> tl;
    const ActiveSet<S> a = tl.select_active(ps, cells, R, next, gap);
    const auto hl = active_slots(a);
    auto ids = to_host(ps.ids());
    std::set<ParticleId> got;
    for (int k = 0; k < a.count; ++k) got.insert(ids(hl(k)));
    std::set<ParticleId> want = due;
    want.insert(woken.begin(), woken.end());
    EXPECT_EQ(got, want) << "limiter gap " << gap;
    EXPECT_EQ(tl.counts().woken, static_cast<long>(woken.size())) << "limiter gap " << gap;
  }
}

TYPED_TEST(ActiveSetOfBins, MatchesBruteForce) {
  check_active_set<TypeParam::dim, typename TypeParam::space>(false);
}
TYPED_TEST(ActiveSetOfBins, MatchesBruteForceAtAFrontWithWalls) {
  check_active_set<TypeParam::dim, typename TypeParam::space>(true);
}

}  // namespace
}  // namespace ksph::test
