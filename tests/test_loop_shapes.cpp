// Every loop shape (CPU windows, CPU compacted list, GPU team lanes) runs the
// evaluator on exactly the pairs an O(N^2) brute force finds, with a different
// search radius per particle and every kind of boundary; and the reach map
// bounds the radius of every particle whose sphere holds a point.
#include <algorithm>
#include <cmath>
#include <limits>

#include "neighbors/far_reach.hpp"
#include "neighbors/neighbor_loop.hpp"
#include "neighbors/reach.hpp"
#include "test_support.hpp"

namespace ksph::test {
namespace {

// Sums over the neighbours of each particle: count, ids, squared ids, distances,
// mirror bits; maxima of distance and id. The particle itself (same id, not
// mirrored) does not count.
template <int Dim, class Space>
struct ProbeEval {
  enum { Count, IdSum, IdSquares, DistSum, MirrorSum, NS };
  static constexpr int n_sum = NS, n_max = 2, n_j = 1;
  struct I {
    double R;
    Real id;
  };
  ScalarView<Space> search, id;  // per-particle radius and id (as Real)
  Kokkos::View<double * [NS + 2], typename Space::memory_space> out;

  KOKKOS_INLINE_FUNCTION I load_i(int i) const { return I{static_cast<double>(search(i)), id(i)}; }
  KOKKOS_INLINE_FUNCTION double radius(int, const I& iv) const { return iv.R; }
  const Real* j_field(int) const { return id.data(); }
  KOKKOS_FORCEINLINE_FUNCTION void pair(const I& iv, const Real (&jv)[1], const Real (&)[Dim], Real r2,
                                        int mirror, Real (&sum)[NS], Real (&mx)[2]) const {
    const bool self = jv[0] == iv.id && mirror == 0;
    const Real r = math::sqrt(r2), lowest = Kokkos::reduction_identity<Real>::max();
    sum[Count] = self ? Real(0) : Real(1);
    sum[IdSum] = self ? Real(0) : jv[0];
    sum[IdSquares] = self ? Real(0) : jv[0] * jv[0];
    sum[DistSum] = self ? Real(0) : r;
    sum[MirrorSum] = self ? Real(0) : Real(mirror);
    mx[0] = self ? lowest : r;
    mx[1] = self ? lowest : jv[0];
  }
  KOKKOS_INLINE_FUNCTION void finish(int i, const I&, const SumsOf<ProbeEval>& acc) const {
    for (int k = 0; k < NS; ++k) out(i, k) = acc.sum[k];
    out(i, NS) = acc.max[0];
    out(i, NS + 1) = acc.max[1];
  }
};

// The same sums by brute force on the host: minimum image on periodic axes, the
// particle and its reflections in both walls on wall axes.
template <int Dim>
std::vector<std::array<double, ProbeEval<Dim, Kokkos::DefaultHostExecutionSpace>::NS + 2>> brute_probe(
    const Points<Dim>& p, const std::vector<double>& R, const Box<Dim>& box) {
  constexpr int NS = ProbeEval<Dim, Kokkos::DefaultHostExecutionSpace>::NS;
  const double lowest = -std::numeric_limits<double>::max();
  std::vector<std::array<double, NS + 2>> out(p.size());
  int images = 1;
  for (int d = 0; d < Dim; ++d) images *= box.wall[d] ? 3 : 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto& o = out[i];
    o.fill(0.0);
    o[NS] = o[NS + 1] = lowest;
    for (std::size_t j = 0; j < p.size(); ++j)
      for (int im = 0; im < images; ++im) {
        int mirror = 0, code = im;
        double r2 = 0;
        for (int d = 0; d < Dim; ++d) {
          double xj = p[j][d];
          if (box.wall[d]) {
            const int which = code % 3;
            code /= 3;
            if (which == 1) xj = 2 * box.lo[d] - xj, mirror |= 1 << d;
            if (which == 2) xj = 2 * (box.lo[d] + box.extent[d]) - xj, mirror |= 1 << d;
          }
          double dx = p[i][d] - xj;
          if (box.periodic[d]) dx -= box.extent[d] * std::round(dx / box.extent[d]);
          r2 += dx * dx;
        }
        if ((i == j && mirror == 0) || !(r2 < R[i] * R[i])) continue;
        const double id = static_cast<double>(j + 1), r = std::sqrt(r2);
        o[0] += 1, o[1] += id, o[2] += id * id, o[3] += r, o[4] += mirror;
        o[NS] = std::max(o[NS], r), o[NS + 1] = std::max(o[NS + 1], id);
      }
  }
  return out;
}

template <LoopShape Shape, int Dim, class Space>
void check_shape(const Points<Dim>& pts, const std::vector<double>& R, const Box<Dim>& box, double width) {
  constexpr int NS = ProbeEval<Dim, Space>::NS;
  const int n = static_cast<int>(pts.size());
  auto ps = make_particles<Dim, Space>(pts);
  ScalarView<Space> search("search", padded(n)), id("id", padded(n));
  {
    auto hs = Kokkos::create_mirror_view(search);
    auto hi = Kokkos::create_mirror_view(id);
    for (int i = 0; i < n; ++i) hs(i) = static_cast<Real>(R[i]), hi(i) = static_cast<Real>(i + 1);
    Kokkos::deep_copy(search, hs);
    Kokkos::deep_copy(id, hi);
  }
  CellList<Dim, Space> cells;
  cells.build(make_cell_grid(box, width, ps.size()), ps.position(), ps.size());
  // the probe's radius and id travel with the particles
  const auto perm = cells.permutation();
  ScalarView<Space> s2("s2", padded(n)), id2("id2", padded(n));
  Kokkos::parallel_for(
      Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int k) {
        s2(k) = search(perm(k));
        id2(k) = id(perm(k));
      });
  ps.reorder(perm);
  cells.mark_reordered();
  Kokkos::View<double * [NS + 2], typename Space::memory_space> out("out", n);
  for_each_neighbor<Shape>("test::probe", cells, ps.position(), ProbeEval<Dim, Space>{s2, id2, out},
                           ActiveSet<Space>::all(n));
  const auto want = brute_probe<Dim>(pts, R, box);
  auto got = to_host(out);
  auto hid = to_host(id2);
  std::size_t pairs = 0;
  for (int k = 0; k < n; ++k) {
    const auto& w = want[static_cast<std::size_t>(hid(k)) - 1];
    for (int q = 0; q < NS + 2; ++q)
      ASSERT_NEAR(got(k, q), w[q], 1e-9 * (1.0 + std::fabs(w[q])))
          << loop_shape_name(Shape) << ": particle id " << hid(k) << ", sum " << q;
    pairs += static_cast<std::size_t>(w[0]);
  }
  EXPECT_GT(pairs, pts.size()) << "the case finds neighbours";
}

template <class C>
class LoopShapes : public ::testing::Test {};
TYPED_TEST_SUITE(LoopShapes, AllConfigs, ConfigName);

template <int Dim, class Space>
void check_all_shapes(const Points<Dim>& pts, const std::vector<double>& R, const Box<Dim>& box,
                      double width) {
  if constexpr (is_host_space<Space>) {
    check_shape<LoopShape::Windows, Dim, Space>(pts, R, box, width);
    check_shape<LoopShape::CompactList, Dim, Space>(pts, R, box, width);
  }
  check_shape<LoopShape::TeamWindows, Dim, Space>(pts, R, box, width);
}

TYPED_TEST(LoopShapes, RandomRadiiMatchBruteForce) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  const std::size_t n = D == 1 ? 300 : 500;
  const double base = D == 1 ? 0.04 : (D == 2 ? 0.09 : 0.17);
  for (int kind : {0, 1, 2}) {  // open, periodic, walls
    Box<D> box;
    for (int d = 0; d < D; ++d)
      box.lo[d] = -0.2, box.extent[d] = 1.0 + 0.1 * d, box.periodic[d] = kind == 1, box.wall[d] = kind == 2;
    std::array<double, D> hi;
    for (int d = 0; d < D; ++d) hi[d] = box.lo[d] + box.extent[d];
    const auto pts = random_points<D>(n, box.lo, hi, 31 + kind);
    std::mt19937_64 rng(7 + kind);
    std::vector<double> R(n);
    for (auto& r : R) r = base * std::uniform_real_distribution<double>(0.5, 1.6)(rng);
    for (double width : {base, 0.45 * base, 2.2 * base}) {
      SCOPED_TRACE("boundary kind " + std::to_string(kind) + ", cell width " + std::to_string(width));
      check_all_shapes<D, S>(pts, R, box, width);
    }
  }
}

TYPED_TEST(LoopShapes, MoreNeighboursThanTheCompactBufferHolds) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  Box<D> box;
  for (int d = 0; d < D; ++d) box.lo[d] = 0, box.extent[d] = 1, box.periodic[d] = false, box.wall[d] = d == 0;
  std::array<double, D> hi;
  hi.fill(1.0);
  const std::size_t n = 1500;  // each sees all the others, and their mirror ghosts along x
  const auto pts = random_points<D>(n, box.lo, hi, 5);
  const std::vector<double> R(n, 3.0);
  check_all_shapes<D, S>(pts, R, box, 0.3);
}

TYPED_TEST(LoopShapes, RefusesParticlesOutOfCellOrder) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  Box<D> box;
  for (int d = 0; d < D; ++d) box.lo[d] = 0, box.extent[d] = 1;
  std::array<double, D> hi;
  hi.fill(1.0);
  auto ps = make_particles<D, S>(random_points<D>(50, box.lo, hi, 3));
  CellList<D, S> cells;
  cells.build(make_cell_grid(box, 0.2, ps.size()), ps.position(), ps.size());
  ScalarView<S> r("r", padded(50)), id("id", padded(50));
  Kokkos::View<double * [ProbeEval<D, S>::NS + 2], typename S::memory_space> out("out", 50);
  EXPECT_THROW(for_each_neighbor<LoopShape::TeamWindows>("test::unordered", cells, ps.position(),
                                                         ProbeEval<D, S>{r, id, out}, ActiveSet<S>::all(50)),
               std::logic_error);
}

struct RadiusOf {
  ScalarView<Kokkos::DefaultHostExecutionSpace> r;
  KOKKOS_INLINE_FUNCTION double operator()(int i) const { return r(i); }
};

// The reach at each particle is at least the radius of every particle whose sphere holds it,
// and far_reach finds the largest such radius exactly: the CPU shapes' walk over
// the reach map's cells and the GPU shape's sweep of every candidate, bit for bit.
// spread: R spans e^spread; wide spreads (many cells) take the cube, narrow ones the ball.
template <int D>
void check_reach(double spread) {
  using S = Kokkos::DefaultHostExecutionSpace;
  for (int kind : {0, 1, 2}) {  // open, periodic, walls
    const bool periodic = kind == 1;
    Box<D> box;
    for (int d = 0; d < D; ++d)
      box.lo[d] = 0, box.extent[d] = 1, box.periodic[d] = periodic, box.wall[d] = kind == 2;
    std::array<double, D> hi;
    hi.fill(1.0);
    const std::size_t n = 800;
    auto pts = random_points<D>(n, box.lo, hi, 13);
    std::mt19937_64 rng(2);
    std::vector<double> R(n);
    for (auto& r : R) r = 0.02 * std::exp(std::uniform_real_distribution<double>(0.0, spread)(rng));
    auto ps = make_particles<D, S>(pts);
    CellList<D, S> cells;
    cells.build(make_cell_grid(box, 0.03, n), ps.position(), n);
    const auto perm = to_host(cells.permutation());
    ps.reorder(cells.permutation());
    cells.mark_reordered();
    ScalarView<S> rs("r", padded(n));
    for (std::size_t k = 0; k < n; ++k) rs(k) = static_cast<Real>(R[perm(k)]);
    ReachMap<D, S> reach;
    reach.build(cells, RadiusOf{rs});
    auto x = to_host(ps.position());
    ScalarView<S> walked("walked", padded(n)), swept("swept", padded(n));
    const auto all = ActiveSet<S>::all(static_cast<int>(n));
    far_reach<LoopShape::Windows>(cells, ps.position(), rs, 1.0, reach, all, walked);
    far_reach<LoopShape::TeamWindows>(cells, ps.position(), rs, 1.0, reach, all, swept);
    // the half shell's radius, of the j ahead only: the walk against the sweep of those windows
    ScalarView<S> ahead_walked("ahead_walked", padded(n)), ahead_swept("ahead_swept", padded(n));
    far_reach_ahead(cells, ps.position(), rs, 1.0, reach, static_cast<int>(n), ahead_walked);
    {
      using Eval = FarReachEval<D, S>;
      const Eval ev{ps.position(), rs, Real(1), reach.lookup(), ahead_swept};
      detail::run_host_ahead("sweep_ahead", detail::LoopData<D, S, Eval>(cells, ps.position(), ev), ev,
                             static_cast<int>(n));
    }
    int narrower = 0;
    double tightest = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      double xi[D];
      for (int d = 0; d < D; ++d) xi[d] = x(k, d);
      double need = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        double r2 = 0;
        for (int d = 0; d < D; ++d) {
          double dx = xi[d] - x(j, d);
          if (periodic) dx -= std::round(dx);
          r2 += dx * dx;
        }
        if (r2 < rs(j) * rs(j)) need = std::max(need, static_cast<double>(rs(j)));
      }
      need = std::max(need, static_cast<double>(rs(k)));  // its own sphere holds it
      const double got = reach.lookup()(xi);
      ASSERT_GE(got, need) << "particle " << k;
      ASSERT_GE(walked(k), need) << "particle " << k;
      ASSERT_LE(walked(k), need * (1.0 + (sizeof(Real) == 8 ? 1e-12 : 3e-6))) << "particle " << k;
      ASSERT_EQ(walked(k), swept(k)) << "particle " << k;
      ASSERT_EQ(ahead_walked(k), ahead_swept(k)) << "particle " << k << ", box kind " << kind;
      ASSERT_LE(ahead_walked(k), walked(k)) << "particle " << k;
      ASSERT_GE(ahead_walked(k), rs(k)) << "particle " << k;
      narrower += ahead_walked(k) < walked(k);
      tightest = std::max(tightest, need / got);
    }
    EXPECT_GT(tightest, 0.5) << "the bound is not vacuous";
    EXPECT_GT(narrower, 0) << "the half shell's radius leaves out the j behind";
  }
}

// 0.02 .. 0.24 (1D: up to 8 cells, the cube) and 0.02 .. 0.033 (at most 2 cells, the ball)
TEST(Reach, BoundsEveryRadiusThatReaches1D) { check_reach<1>(2.5), check_reach<1>(0.5); }
TEST(Reach, BoundsEveryRadiusThatReaches2D) { check_reach<2>(2.5), check_reach<2>(0.5); }
TEST(Reach, BoundsEveryRadiusThatReaches3D) { check_reach<3>(2.5), check_reach<3>(0.5); }

}  // namespace
}  // namespace ksph::test
