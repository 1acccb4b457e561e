// Neighbour sets from the cell list equal an O(N^2) brute-force search.
#include <algorithm>
#include <cmath>
#include <map>

#include "neighbor_functors.hpp"
#include "neighbors/neighbor_loop.hpp"
#include "test_support.hpp"

namespace ksph::test {
namespace {

struct Neighbor {
  ParticleId id;
  int mirror;
  double dist;
  bool operator<(const Neighbor& o) const {
    return std::tie(id, mirror, dist) < std::tie(o.id, o.mirror, o.dist);
  }
};
template <int Dim>
using NeighborMap = std::map<ParticleId, std::vector<Neighbor>>;

// Brute force on the host: the minimum image on periodic axes, and on wall axes
// the particle itself plus its reflections in the lower and upper wall.
template <int Dim>
NeighborMap<Dim> brute_force(const Points<Dim>& p, const Box<Dim>& box, double radius) {
  NeighborMap<Dim> out;
  int images = 1;
  for (int d = 0; d < Dim; ++d) images *= (box.wall[d] && !box.periodic[d]) ? 3 : 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto& list = out[1000 + 7 * i];
    for (std::size_t j = 0; j < p.size(); ++j) {
      for (int im = 0; im < images; ++im) {
        int mirror = 0, code = im;
        double r2 = 0;
        for (int d = 0; d < Dim; ++d) {
          double xj = p[j][d];
          if (box.wall[d] && !box.periodic[d]) {
            const int which = code % 3;  // 0 itself, 1 lower wall, 2 upper wall
            code /= 3;
            if (which == 1) xj = 2 * box.lo[d] - xj, mirror |= 1 << d;
            if (which == 2) xj = 2 * (box.lo[d] + box.extent[d]) - xj, mirror |= 1 << d;
          }
          double dx = p[i][d] - xj;
          if (box.periodic[d]) dx -= box.extent[d] * std::round(dx / box.extent[d]);
          r2 += dx * dx;
        }
        if ((i != j || mirror) && r2 < radius * radius) list.push_back({1000 + 7 * j, mirror, std::sqrt(r2)});
      }
    }
    std::sort(list.begin(), list.end());
  }
  return out;
}

// Neighbour lists through the cell list and the windows, keyed by id. `width`
// is the grid's cell width relative to the radius: the windows must find every
// neighbour whatever the grid (cells narrower than the radius, or wider).
template <int Dim, class Space>
NeighborMap<Dim> cell_search(ParticleSet<Dim, Space>& ps, const Box<Dim>& box, double radius,
                             double width = 1.0) {
  CellList<Dim, Space> cells;
  cells.build(make_cell_grid(box, std::min(width * radius, max_search_radius(box)), ps.size()), ps.position(),
              ps.size());
  ps.reorder(cells.permutation());
  cells.mark_reordered();
  const int n = static_cast<int>(ps.size());
  IndexView<Space> count("count", n), start("start", n + 1);
  for_each_candidate("test::count", cells, ps.position(), radius,
                     CountNeighbors<Dim, Space>{radius * radius, count});
  int total = 0;
  Kokkos::parallel_scan(
      Kokkos::RangePolicy<Space>(0, n + 1),
      KOKKOS_LAMBDA(int i, int& s, bool final) {
        if (final) start(i) = s;
        if (i < n) s += count(i);
      },
      total);
  IdView<Space> nbr_id("nbr_id", total);
  IndexView<Space> nbr_mirror("nbr_mirror", total);
  ScalarView<Space> nbr_dist("nbr_dist", total);
  for_each_candidate(
      "test::list", cells, ps.position(), radius,
      ListNeighbors<Dim, Space>{radius * radius, start, ps.ids(), nbr_id, nbr_mirror, nbr_dist});
  auto h_start = to_host(start);
  auto h_ids = to_host(ps.ids());
  auto h_nid = to_host(nbr_id);
  auto h_nd = to_host(nbr_dist);
  auto h_nm = to_host(nbr_mirror);
  NeighborMap<Dim> out;
  for (int i = 0; i < n; ++i) {
    auto& list = out[h_ids(i)];
    for (int k = h_start(i); k < h_start(i + 1); ++k) list.push_back({h_nid(k), h_nm(k), h_nd(k)});
    std::sort(list.begin(), list.end());
  }
  return out;
}

// Returns the number of pairs compared, so callers can check the case is not vacuous.
template <int Dim>
std::size_t expect_same(const NeighborMap<Dim>& got, const NeighborMap<Dim>& want) {
  EXPECT_EQ(got.size(), want.size());
  std::size_t pairs = 0;
  for (const auto& [id, list] : want) {
    const auto it = got.find(id);
    EXPECT_NE(it, got.end()) << "id " << id << " lost";
    if (it == got.end()) return 0;
    EXPECT_EQ(it->second.size(), list.size()) << "neighbour count of id " << id;
    if (it->second.size() != list.size()) return 0;
    for (std::size_t k = 0; k < list.size(); ++k) {
      EXPECT_EQ(it->second[k].id, list[k].id) << "id " << id;
      EXPECT_EQ(it->second[k].mirror, list[k].mirror) << "id " << id;
      EXPECT_NEAR(it->second[k].dist, list[k].dist, 1e-12) << "id " << id;
    }
    pairs += list.size();
  }
  return pairs;
}

template <class C>
class NeighborSearch : public ::testing::Test {};
TYPED_TEST_SUITE(NeighborSearch, AllConfigs, ConfigName);

template <int Dim>
Box<Dim> unit_box(std::array<bool, Dim> periodic, double scale = 1.0) {
  Box<Dim> b;
  for (int d = 0; d < Dim; ++d)
    b.lo[d] = -0.3 * scale, b.extent[d] = scale * (1.0 + 0.2 * d), b.periodic[d] = periodic[d];
  return b;
}

template <int Dim>
std::array<double, Dim> hi_of(const Box<Dim>& b) {
  std::array<double, Dim> h;
  for (int d = 0; d < Dim; ++d) h[d] = b.lo[d] + b.extent[d];
  return h;
}

TYPED_TEST(NeighborSearch, RandomMatchesBruteForce) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  const std::size_t n = D == 1 ? 400 : (D == 2 ? 700 : 700);
  int patterns = 1;
  for (int d = 0; d < D; ++d) patterns *= 3;
  for (int pattern = 0; pattern < patterns; ++pattern) {  // per axis: open, periodic, wall
    std::array<bool, D> periodic, wall;
    for (int d = 0, c = pattern; d < D; ++d, c /= 3) periodic[d] = c % 3 == 1, wall[d] = c % 3 == 2;
    Box<D> box = unit_box<D>(periodic);
    box.wall = wall;
    const auto pts = random_points<D>(n, box.lo, hi_of(box), 17 + pattern);
    for (double radius : {0.03, 0.11, 0.29, 0.45}) {
      for (double width : {1.0, 0.37, 2.5}) {
        SCOPED_TRACE("periodic pattern " + std::to_string(pattern) + ", radius " + std::to_string(radius) +
                     ", cell width " + std::to_string(width) + " radii");
        auto ps = make_particles<D, S>(pts);
        EXPECT_GT(expect_same<D>(cell_search(ps, box, radius, width), brute_force<D>(pts, box, radius)), 0u);
      }
    }
  }
}

TYPED_TEST(NeighborSearch, LatticeMatchesBruteForce) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  // A lattice puts many pairs exactly at multiples of the spacing: a cutoff at
  // 1.5 and 2.5 spacings keeps the comparison away from exact ties.
  const int side = D == 1 ? 64 : (D == 2 ? 24 : 10);
  const double dx = 1.0 / side;
  Points<D> pts;
  std::array<int, D> c{};
  for (int k = 0; k < static_cast<int>(std::pow(side, D)); ++k) {
    int r = k;
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) c[d] = r % side, r /= side, p[d] = (c[d] + 0.5) * dx;
    pts.push_back(p);
  }
  for (int kind : {0, 1, 2}) {  // open, periodic, walls
    Box<D> box;
    for (int d = 0; d < D; ++d)
      box.lo[d] = 0, box.extent[d] = 1, box.periodic[d] = kind == 1, box.wall[d] = kind == 2;
    for (double radius : {1.5 * dx, 2.5 * dx}) {
      auto ps = make_particles<D, S>(pts);
      EXPECT_GT(expect_same<D>(cell_search(ps, box, radius), brute_force<D>(pts, box, radius)), pts.size());
    }
  }
}

TYPED_TEST(NeighborSearch, EdgeCases) {
  constexpr int D = TypeParam::dim;
  using S = typename TypeParam::space;
  std::array<bool, D> all_periodic, none_periodic;
  all_periodic.fill(true);
  none_periodic.fill(false);
  const Box<D> per = unit_box<D>(all_periodic), wall = unit_box<D>(none_periodic);
  {  // N = 0 and N = 1
    Points<D> none, one(1, per.lo);
    auto p0 = make_particles<D, S>(none);
    EXPECT_TRUE(cell_search(p0, per, 0.1).empty());
    auto p1 = make_particles<D, S>(one);
    auto got = cell_search(p1, wall, 0.1);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_TRUE(got.begin()->second.empty());
  }
  {  // every particle in one cell, most cells empty
    auto pts2 = random_points<D>(60, per.lo, per.lo, 4);
    std::mt19937_64 rng(5);
    for (auto& p : pts2)
      for (int d = 0; d < D; ++d) p[d] += 0.01 * std::uniform_real_distribution<double>(0, 1)(rng);
    for (const Box<D>& box : {per, wall}) {
      auto ps = make_particles<D, S>(pts2);
      expect_same<D>(cell_search(ps, box, 0.05), brute_force<D>(pts2, box, 0.05));
    }
  }
  {  // particles exactly on the upper and lower edges of the box
    auto pts = random_points<D>(200, per.lo, hi_of(per), 6);
    for (int d = 0; d < D; ++d) pts[d][d] = per.lo[d] + per.extent[d], pts[D + d][d] = per.lo[d];
    for (const Box<D>& box : {per, wall}) {
      auto ps = make_particles<D, S>(pts);
      expect_same<D>(cell_search(ps, box, 0.15), brute_force<D>(pts, box, 0.15));
    }
  }
  {  // fewer than 3 cells along periodic axes: each neighbour counted once
    auto pts = random_points<D>(120, per.lo, hi_of(per), 7);
    for (double radius : {0.34, 0.45}) {  // 2 cells, then 2 or 1 cells per axis
      auto ps = make_particles<D, S>(pts);
      expect_same<D>(cell_search(ps, per, radius), brute_force<D>(pts, per, radius));
    }
  }
  {  // radius larger than the whole box on open axes: everybody is a neighbour
    auto pts = random_points<D>(80, wall.lo, hi_of(wall), 8);
    auto ps = make_particles<D, S>(pts);
    const auto got = cell_search(ps, wall, 10.0);
    for (const auto& [id, list] : got) EXPECT_EQ(list.size(), pts.size() - 1);
    expect_same<D>(got, brute_force<D>(pts, wall, 10.0));
  }
  {  // walls on every axis, one cell wide: both mirror ghosts of each particle
    Box<D> walled = wall;
    walled.wall.fill(true);
    auto pts = random_points<D>(40, wall.lo, hi_of(wall), 9);
    for (double radius : {0.2, 3.0}) {
      auto ps = make_particles<D, S>(pts);
      expect_same<D>(cell_search(ps, walled, radius), brute_force<D>(pts, walled, radius));
    }
  }
}

}  // namespace
}  // namespace ksph::test
