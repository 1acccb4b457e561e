// Counts, offsets and permutation of the counting sort are consistent, the
// reorder keeps every attribute attached to its id, and bad input is rejected.
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include "neighbors/cell_list.hpp"
#include "test_support.hpp"

namespace ksph::test {
namespace {

template <class C>
class CellListTest : public ::testing::Test {};
TYPED_TEST_SUITE(CellListTest, AllConfigs, ConfigName);

template <int Dim>
Box<Dim> box_of(double lo, double hi, bool periodic) {
  Box<Dim> b;
  for (int d = 0; d < Dim; ++d) b.lo[d] = lo, b.extent[d] = hi - lo, b.periodic[d] = periodic;
  return b;
}

TYPED_TEST(CellListTest, CountsOffsetsPermutationConsistent) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  const auto box = box_of<D>(0.0, 1.0, false);
  std::array<double, D> hi;
  hi.fill(1.0);
  const auto pts = random_points<D>(3000, box.lo, hi, 11);
  auto ps = make_particles<D, S>(pts);
  CellList<D, S> cells;
  const auto grid = make_cell_grid(box, 0.07, pts.size());
  cells.build(grid, ps.position(), ps.size());
  auto counts = to_host(cells.counts());
  auto offsets = to_host(cells.offsets());
  auto perm = to_host(cells.permutation());
  auto cell_of = to_host(cells.cell_index());
  ASSERT_EQ(static_cast<int>(counts.extent(0)), grid.total);
  ASSERT_EQ(static_cast<int>(offsets.extent(0)), grid.total + 1);
  // offsets are the exclusive prefix sum of counts
  int sum = 0;
  for (int c = 0; c < grid.total; ++c) {
    EXPECT_EQ(offsets(c), sum);
    sum += counts(c);
  }
  EXPECT_EQ(offsets(grid.total), static_cast<int>(pts.size()));
  // the permutation is a bijection, and slot ranges hold their cell's particles in index order
  std::vector<int> seen(pts.size(), 0);
  for (int c = 0; c < grid.total; ++c)
    for (int k = offsets(c); k < offsets(c + 1); ++k) {
      ASSERT_GE(perm(k), 0);
      ASSERT_LT(perm(k), static_cast<int>(pts.size()));
      ++seen[perm(k)];
      EXPECT_EQ(cell_of(perm(k)), c);
      if (k > offsets(c)) EXPECT_LT(perm(k - 1), perm(k));
    }
  for (int s : seen) EXPECT_EQ(s, 1);
  // each particle's cell really contains it
  for (std::size_t i = 0; i < pts.size(); ++i) {
    int cc[D];
    grid.coords(cell_of(i), cc);
    for (int d = 0; d < D; ++d) {
      EXPECT_GE(pts[i][d], cc[d] / grid.inv_cell[d] - 1e-12);
      EXPECT_LE(pts[i][d], (cc[d] + 1) / grid.inv_cell[d] + 1e-12);
    }
  }
  // cells are at least the width across, x_split fine cells of one width along x
  for (int d = 0; d < D; ++d) EXPECT_GE((d == 0 ? grid.x_split : 1) / grid.inv_cell[d], 0.07);
  EXPECT_EQ(grid.n[0] % grid.x_split, 0);
}

TYPED_TEST(CellListTest, ReorderKeepsAttributesWithTheirId) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  const auto box = box_of<D>(-1.0, 2.0, true);
  std::array<double, D> hi;
  hi.fill(2.0);
  const auto pts = random_points<D>(2000, box.lo, hi, 12);
  FieldSet fields;
  fields.add(Scalar::Density).add(Scalar::InternalEnergy).add(Vector::Acceleration);
  auto ps = make_particles<D, S>(pts, fields);
  // attributes as functions of the id, so a detached value shows
  auto ids = to_host(ps.ids());
  auto rho = Kokkos::create_mirror_view(ps.scalar(Scalar::Density));
  auto u = Kokkos::create_mirror_view(ps.scalar(Scalar::InternalEnergy));
  auto m = Kokkos::create_mirror_view(ps.mass());
  auto v = Kokkos::create_mirror_view(ps.velocity());
  auto a = Kokkos::create_mirror_view(ps.vector(Vector::Acceleration));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    rho(i) = 1.0 + ids(i), u(i) = 2.0 * ids(i), m(i) = 0.5 * ids(i);
    for (int d = 0; d < D; ++d) v(i, d) = ids(i) + 0.1 * d, a(i, d) = -1.0 * ids(i) - d;
  }
  Kokkos::deep_copy(ps.scalar(Scalar::Density), rho);
  Kokkos::deep_copy(ps.scalar(Scalar::InternalEnergy), u);
  Kokkos::deep_copy(ps.mass(), m);
  Kokkos::deep_copy(ps.velocity(), v);
  Kokkos::deep_copy(ps.vector(Vector::Acceleration), a);

  CellList<D, S> cells;
  for (int round = 0; round < 2; ++round) {  // twice: the scratch buffer is reused
    cells.build(make_cell_grid(box, 0.2, ps.size()), ps.position(), ps.size());
    ps.reorder(cells.permutation());
    cells.mark_reordered();
  }
  auto ids2 = to_host(ps.ids());
  auto x2 = to_host(ps.position());
  auto rho2 = to_host(ps.scalar(Scalar::Density));
  auto u2 = to_host(ps.scalar(Scalar::InternalEnergy));
  auto m2 = to_host(ps.mass());
  auto v2 = to_host(ps.velocity());
  auto a2 = to_host(ps.vector(Vector::Acceleration));
  std::set<ParticleId> unique;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const ParticleId id = ids2(k);
    unique.insert(id);
    const std::size_t i = (id - 1000) / 7;  // make_particles' id scheme
    ASSERT_LT(i, pts.size());
    EXPECT_EQ(rho2(k), 1.0 + id);
    EXPECT_EQ(u2(k), 2.0 * id);
    EXPECT_EQ(m2(k), 0.5 * id);
    for (int d = 0; d < D; ++d) {
      EXPECT_EQ(x2(k, d), pts[i][d]);
      EXPECT_EQ(v2(k, d), id + 0.1 * d);
      EXPECT_EQ(a2(k, d), -1.0 * id - d);
    }
  }
  EXPECT_EQ(unique.size(), pts.size());
  // in cell order now: a fresh build leaves the permutation the identity
  cells.build(make_cell_grid(box, 0.2, ps.size()), ps.position(), ps.size());
  auto perm = to_host(cells.permutation());
  for (std::size_t k = 0; k < pts.size(); ++k) EXPECT_EQ(perm(k), static_cast<int>(k));
}

// After particles in cell order move a little (a substep), the reorder of only
// the displaced slots gives every attribute what the whole permutation gives.
TYPED_TEST(CellListTest, ReorderOfTheMovedSlotsMatchesTheWholePermutation) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  const auto box = box_of<D>(0.0, 1.0, true);
  std::array<double, D> hi;
  hi.fill(1.0);
  const auto pts = random_points<D>(4000, box.lo, hi, 5);
  FieldSet fields;
  fields.add(Scalar::Density).add(Vector::Acceleration);
  auto ps = make_particles<D, S>(pts, fields);
  auto rho = Kokkos::create_mirror_view(ps.scalar(Scalar::Density));
  auto a = Kokkos::create_mirror_view(ps.vector(Vector::Acceleration));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    rho(i) = 1.0 + 0.5 * i;
    for (int d = 0; d < D; ++d) a(i, d) = -2.0 * i - d;
  }
  Kokkos::deep_copy(ps.scalar(Scalar::Density), rho);
  Kokkos::deep_copy(ps.vector(Vector::Acceleration), a);
  const auto grid = make_cell_grid(box, 0.1, ps.size());
  CellList<D, S> cells;
  cells.build(grid, ps.position(), ps.size(), ps.ids());
  ps.reorder(cells.permutation());
  // one particle in 50 moves by up to half a cell (0.1 wide): some change cell, most stay
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.position());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> step(-0.05, 0.05);
  for (std::size_t i = 0; i < pts.size(); i += 50)
    for (int d = 0; d < D; ++d) x(i, d) = std::fmod(x(i, d) + step(rng) + 1.0, 1.0);
  Kokkos::deep_copy(ps.position(), x);
  cells.build(grid, ps.position(), ps.size(), ps.ids());
  ParticleSet<D, S> whole(ps.size(), fields);
  whole.copy_from(ps);
  const int moved = cells.displaced();
  ASSERT_GT(moved, 0);
  ASSERT_LT(moved, static_cast<int>(ps.size()));  // a real subset
  auto slots = to_host(cells.moved());
  auto perm = to_host(cells.permutation());
  for (int k = 0; k < moved; ++k) EXPECT_NE(perm(slots(k)), slots(k));
  ps.reorder(cells.permutation(), cells.moved(), moved);
  whole.reorder(cells.permutation());
  const auto ids1 = to_host(ps.ids()), ids2 = to_host(whole.ids());
  const auto x1 = to_host(ps.position()), x2 = to_host(whole.position());
  const auto r1 = to_host(ps.scalar(Scalar::Density)), r2 = to_host(whole.scalar(Scalar::Density));
  const auto a1 = to_host(ps.vector(Vector::Acceleration)), a2 = to_host(whole.vector(Vector::Acceleration));
  for (std::size_t k = 0; k < pts.size(); ++k) {
    ASSERT_EQ(ids1(k), ids2(k)) << "slot " << k;
    EXPECT_EQ(r1(k), r2(k));
    for (int d = 0; d < D; ++d) {
      EXPECT_EQ(x1(k, d), x2(k, d));
      EXPECT_EQ(a1(k, d), a2(k, d));
    }
  }
}

// CellGrid::cell_of (what the ghost placement compares) is the cell the bin
// puts a particle in, also on the upper face of a periodic axis (the lower
// face's cell) and of a wall axis (the last cell).
TYPED_TEST(CellListTest, CellOfAPointIsTheCellTheBinSortsItInto) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  for (bool periodic : {true, false}) {
    const auto box = box_of<D>(0.0, 1.0, periodic);
    std::array<double, D> hi;
    hi.fill(1.0);
    auto pts = random_points<D>(500, box.lo, hi, 5);
    for (int d = 0; d < D; ++d) {  // on the upper face along d
      auto p = pts[d];
      p[d] = 1.0;
      pts.push_back(p);
    }
    auto ps = make_particles<D, S>(pts);
    const auto grid = make_cell_grid(box, 0.1, pts.size());
    CellList<D, S> cells;
    cells.build(grid, ps.position(), ps.size());
    const auto cell = to_host(cells.cell_index());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double p[D];
      for (int d = 0; d < D; ++d) p[d] = pts[i][d];
      ASSERT_EQ(grid.cell_of(p), cell(i)) << "point " << i << (periodic ? ", periodic" : ", walls");
    }
    for (int d = 0; d < D; ++d) {
      int c[D];
      grid.coords(cell(pts.size() - D + d), c);
      EXPECT_EQ(c[d], periodic ? 0 : grid.n[d] - 1) << "upper face along " << d;
    }
  }
}

TYPED_TEST(CellListTest, UnrequestedAttributesAreNotAllocated) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  ParticleSet<D, S> plain(10, FieldSet{});
  EXPECT_FALSE(plain.has(Scalar::ViscosityAlpha));
  EXPECT_THROW(plain.scalar(Scalar::ViscosityAlpha), std::logic_error);
  // id, position (always double), velocity and mass (Real)
  EXPECT_EQ(plain.bytes_per_particle(), sizeof(ParticleId) + sizeof(Coord) * D + sizeof(Real) * (1 + D));
  FieldSet with_alpha;
  with_alpha.add(Scalar::ViscosityAlpha);
  ParticleSet<D, S> switched(10, with_alpha);
  EXPECT_EQ(switched.scalar(Scalar::ViscosityAlpha).extent(0), padded(10));
  EXPECT_EQ(switched.bytes_per_particle(), plain.bytes_per_particle() + sizeof(Real));
}

TYPED_TEST(CellListTest, BadInputIsAClearError) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  const auto good = box_of<D>(0.0, 1.0, false);
  auto zero = good, negative = good;
  zero.extent[D - 1] = 0.0;
  negative.extent[0] = -1.0;
  EXPECT_THROW(make_cell_grid(zero, 0.1, 10), std::invalid_argument);
  EXPECT_THROW(make_cell_grid(negative, 0.1, 10), std::invalid_argument);
  EXPECT_THROW(make_cell_grid(good, 0.0, 10), std::invalid_argument);
  EXPECT_THROW(make_cell_grid(good, -0.1, 10), std::invalid_argument);
  EXPECT_THROW(make_cell_grid(good, std::numeric_limits<double>::quiet_NaN(), 10), std::invalid_argument);
  EXPECT_THROW(make_cell_grid(box_of<D>(0.0, 1.0, true), 0.6, 10), std::invalid_argument);

  std::array<double, D> hi;
  hi.fill(1.0);
  auto pts = random_points<D>(20, good.lo, hi, 13);
  CellList<D, S> cells;
  const auto grid = make_cell_grid(good, 0.1, pts.size());
  auto nan_pts = pts;
  nan_pts[7][0] = std::numeric_limits<double>::quiet_NaN();
  auto ps_nan = make_particles<D, S>(nan_pts);
  try {
    cells.build(grid, ps_nan.position(), ps_nan.size());
    ADD_FAILURE() << "NaN position accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particle 7"), std::string::npos) << e.what();
  }
  auto out_pts = pts;
  out_pts[3][D - 1] = 1.5;
  auto ps_out = make_particles<D, S>(out_pts);
  EXPECT_THROW(cells.build(grid, ps_out.position(), ps_out.size()), std::invalid_argument);
}

}  // namespace
}  // namespace ksph::test
