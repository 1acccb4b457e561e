// The domain map's active region (src/parallel/domain_map.hpp): the cells
// marked around a point and the cells a region's halo widens to, against brute
// force over every cell, on periodic and walled axes; the device ghost pick
// (parallel/distribution.hpp) against the host halo lists.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "parallel/distribution.hpp"
#include "parallel/domain_map.hpp"

using namespace ksph;

namespace {

Box<2> unit_box(bool periodic_x, bool periodic_y) {
  Box<2> b;
  b.lo = {0.0, 0.0};
  b.extent = {1.0, 1.0};
  b.periodic = {periodic_x, periodic_y};
  b.wall = {!periodic_x, !periodic_y};
  return b;
}

// Per axis, the distance from x to the cell interval [c w, (c + 1) w) (the
// nearest periodic image on a periodic axis; beyond a wall the edge cell holds
// every point, as DomainGrid::cell puts them there).
double gap(double x, int c, double w, int n, bool periodic) {
  double best = HUGE_VAL;
  for (int image = -1; image <= 1; ++image) {
    if (!periodic && image != 0) continue;
    double lo = c * w + image * n * w, hi = lo + w;
    if (!periodic && c == 0) lo = -HUGE_VAL;
    if (!periodic && c == n - 1) hi = HUGE_VAL;
    best = std::min(best, x < lo ? lo - x : (x >= hi ? x - hi : 0.0));
  }
  return best;
}

}  // namespace

TEST(DomainMap, MarksExactlyTheCellsWithinReachOfAPoint) {
  for (bool periodic : {true, false}) {
    const DomainMap<2, Kokkos::DefaultHostExecutionSpace> map(unit_box(periodic, true), 2);
    const int n = map.grid().n;
    const double w = 1.0 / n;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> pos(-0.05, 1.05), reach(0.0, 0.3);
    int marked_total = 0;
    for (int trial = 0; trial < 200; ++trial) {
      double x[2] = {pos(rng), std::fmod(pos(rng) + 1.0, 1.0)};  // y periodic: inside the box
      const double r = reach(rng);
      std::vector<char> region(map.cells(), 0);
      map.mark_near(region, x, r);
      for (int c = 0; c < map.cells(); ++c) {
        const bool near = gap(x[0], c % n, w, n, periodic) <= r && gap(x[1], c / n, w, n, true) <= r;
        ASSERT_EQ(static_cast<bool>(region[c]), near) << "cell " << c << " point (" << x[0] << ", " << x[1]
                                                      << ") reach " << r << " periodic " << periodic;
        marked_total += near;
      }
    }
    EXPECT_GT(marked_total, 0);
    EXPECT_LT(marked_total, 200 * map.cells());
  }
}

TEST(DomainMap, ARegionWidensToEveryCellWithinTheWidth) {
  for (bool periodic : {true, false}) {
    const DomainMap<2, Kokkos::DefaultHostExecutionSpace> map(unit_box(periodic, periodic), 2);
    const int n = map.grid().n;
    const double w = 1.0 / n;
    std::mt19937_64 rng(11);
    std::uniform_int_distribution<int> cell(0, map.cells() - 1);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<char> region(map.cells(), 0);
      for (int k = 0; k < 3; ++k) region[cell(rng)] = 1;
      const double width = 0.02 + 0.2 * unit(rng);
      const auto wide = map.dilated(region, width);
      int count = 0;
      for (int c = 0; c < map.cells(); ++c) {
        count += wide[c];
        if (region[c]) EXPECT_TRUE(wide[c]);
        // a point of any cell within `width` of a region cell along both axes lies in a widened cell
        for (int q = 0; q < map.cells(); ++q) {
          if (!region[q]) continue;
          const double cx = (c % n + 0.5) * w, cy = (c / n + 0.5) * w;
          const bool near = gap(cx, q % n, w, n, periodic) <= width + 0.5 * w &&
                            gap(cy, q / n, w, n, periodic) <= width + 0.5 * w;
          if (near) EXPECT_TRUE(wide[c]) << "cell " << c << " near region cell " << q;
        }
      }
      EXPECT_LT(count, map.cells()) << "a few cells and a narrow width widen to part of the box";
    }
  }
}

TEST(DomainMap, OnlyTheRegionsCellsTakeGhosts) {
  DomainMap<2, Kokkos::DefaultHostExecutionSpace> map(unit_box(true, true), 2);
  map.cut(std::vector<double>(map.cells(), 1.0));
  const double width = 0.1;
  map.set_halo_widths(std::vector<double>(map.cells(), width), 0);
  const auto& whole = map.halo();
  const std::vector<char> all(map.cells(), 1), none(map.cells(), 0);
  const auto as_all = whole.narrowed(all), as_none = whole.narrowed(none);
  EXPECT_EQ(as_all.box_cells, whole.box_cells);
  EXPECT_TRUE(as_none.targets.empty());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const DomainGrid<2> g = map.grid();
  int sent = 0, checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    double x[2] = {unit(rng), unit(rng)};
    const int c = g.cell(x);
    // x goes to a rank exactly when one of that rank's cells lies within `width` of it
    std::vector<char> near_x(map.cells(), 0);
    map.mark_near(near_x, x, width);
    if (map.owners()[c] != 0) continue;  // rank 0's particles, which may go to rank 1
    bool rank_near = false;
    for (int q = 0; q < map.cells(); ++q) rank_near = rank_near || (near_x[q] && map.owners()[q] == 1);
    auto goes = [&](const HaloLists<2>& h) {
      for (int k = h.offsets[c]; k < h.offsets[c + 1]; ++k)
        if (h.targets[k].rank == 1 && h.within(h.targets[k], x)) return true;
      return false;
    };
    ++checked;
    EXPECT_EQ(goes(whole), rank_near);
    EXPECT_EQ(goes(whole.narrowed(near_x)), rank_near) << "the region of the cells near x keeps it";
    EXPECT_EQ(goes(as_all), rank_near);
    EXPECT_FALSE(goes(as_none));
    // a region without the cells near x: x goes nowhere
    std::vector<char> rest(map.cells(), 1);
    for (int q = 0; q < map.cells(); ++q)
      if (near_x[q]) rest[q] = 0;
    EXPECT_FALSE(goes(whole.narrowed(rest)));
    sent += rank_near;
  }
  EXPECT_GT(sent, 0);
  EXPECT_GT(checked, sent);
}

TEST(DomainMap, EachCellsSupportIsTheLargestReachingIt) {
  for (bool periodic : {true, false}) {
    const DomainMap<2, Kokkos::DefaultHostExecutionSpace> map(unit_box(periodic, true), 2);
    const int n = map.grid().n;
    const double w = 1.0 / n;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int raised = 0;
    for (int trial = 0; trial < 20; ++trial) {
      // a few cells with a wide support (a hot centre), the rest narrow or empty
      std::vector<double> s(map.cells(), 0.0);
      for (int c = 0; c < map.cells(); ++c) s[c] = unit(rng) < 0.2 ? 0.0 : 0.3 * w * unit(rng);
      for (int k = 0; k < 3; ++k) s[static_cast<int>(unit(rng) * map.cells())] = 3.0 * w * unit(rng);
      const auto out = map.supports_reaching(s);
      for (int c = 0; c < map.cells(); ++c) {
        double expect = 0.0;
        for (int q = 0; q < map.cells(); ++q) {
          // per axis, the gap between the boxes of q and c (nearest image on a periodic axis)
          bool reaches = true;
          for (int d = 0; d < 2; ++d) {
            const int a = d ? c / n : c % n, b = d ? q / n : q % n;
            int m = std::abs(a - b);
            if (d == 1 || periodic) m = std::min(m, n - m);
            reaches = reaches && std::max(0, m - 1) * w <= s[q];
          }
          if (reaches && s[q] > 0.0) expect = std::max(expect, s[q]);
        }
        ASSERT_EQ(out[c], expect) << "cell " << c << " trial " << trial << " periodic " << periodic;
        EXPECT_GE(out[c], s[c]);
        raised += out[c] > s[c];
      }
    }
    EXPECT_GT(raised, 0) << "wide supports raise their neighbours' cells";
  }
}

TEST(DomainMap, APointGoesWhereOneOfTheRanksCellsOwnWidthsReachesIt) {
  for (bool periodic : {true, false}) {
    DomainMap<2, Kokkos::DefaultHostExecutionSpace> map(unit_box(periodic, periodic), 2);
    map.cut(std::vector<double>(map.cells(), 1.0));
    const int n = map.grid().n;
    const double w = 1.0 / n;
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> widths(map.cells());
    for (double& v : widths) v = unit(rng) < 0.1 ? 0.25 : 0.01 + 0.05 * unit(rng);
    map.set_halo_widths(widths, 0);
    const auto& halo = map.halo();
    const DomainGrid<2> g = map.grid();
    int sent = 0, checked = 0, by_own_width = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      double x[2] = {unit(rng), unit(rng)};
      const int c = g.cell(x);
      if (map.owners()[c] != 0) continue;
      bool expect = false, within_narrowest = false;
      for (int q = 0; q < map.cells(); ++q) {
        if (map.owners()[q] != 1) continue;
        const double gx = gap(x[0], q % n, w, n, periodic), gy = gap(x[1], q / n, w, n, periodic);
        expect = expect || (gx <= widths[q] && gy <= widths[q]);
        within_narrowest = within_narrowest || (gx <= 0.01 && gy <= 0.01);
      }
      bool goes = false;
      for (int k = halo.offsets[c]; k < halo.offsets[c + 1]; ++k)
        goes = goes || (halo.targets[k].rank == 1 && halo.within(halo.targets[k], x));
      ASSERT_EQ(goes, expect) << "point (" << x[0] << ", " << x[1] << ") periodic " << periodic;
      ++checked;
      sent += goes;
      by_own_width += goes && !within_narrowest;
    }
    EXPECT_GT(sent, 0);
    EXPECT_GT(checked, sent);
    EXPECT_GT(by_own_width, 0) << "some points go only because a cell's own width is wider";
  }
}

// The ghost pick lists, per rank near this one and in rank order, the owned
// particles HaloLists::within sends there, ascending; with more nearby ranks
// than one pass's flag bits (64 ranks, wide halos: 48 near the middle one) and with a few.
TEST(DomainMap, TheGhostPickListsWhatTheHaloListsSend) {
  using Space = Kokkos::DefaultHostExecutionSpace;
  for (int ranks : {3, 64}) {
    DomainMap<2, Space> map(unit_box(true, false), ranks);
    map.cut(std::vector<double>(map.cells(), 1.0));
    std::mt19937_64 rng(ranks);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> widths(map.cells());
    for (double& v : widths) v = ranks == 64 ? 0.3 : 0.02 + 0.1 * unit(rng);
    for (int me : {0, ranks / 2}) {
      map.set_halo_widths(widths, me);
      const auto& halo = map.halo();
      const DomainGrid<2> g = map.grid();
      std::vector<std::array<double, 2>> owned;
      while (owned.size() < 3000) {
        double x[2] = {unit(rng), unit(rng)};
        if (map.owners()[g.cell(x)] == me) owned.push_back({x[0], x[1]});
      }
      const int n = static_cast<int>(owned.size());
      CoordView<2, Space> x("x", n);
      for (int i = 0; i < n; ++i) x(i, 0) = owned[i][0], x(i, 1) = owned[i][1];
      const IndexView<Space> cell = detail::domain_cells<2, Space>(x, n, g);
      detail::DeviceHalo<2, Space> device;
      const std::vector<int> near = device.upload(halo);
      detail::FlagView<Space> flags;
      IndexView<Space> picked;
      std::vector<long> rows(ranks, 0);
      const int total = detail::pick_ghosts<2, Space>(device, near, x, cell, n, flags, picked, rows);
      std::vector<std::vector<int>> to(ranks);  // brute force: every target of every particle's cell
      for (int i = 0; i < n; ++i) {
        const double p[2] = {x(i, 0), x(i, 1)};
        const int c = cell(i);
        for (int k = halo.offsets[c]; k < halo.offsets[c + 1]; ++k)
          if (halo.within(halo.targets[k], p)) to[halo.targets[k].rank].push_back(i);
      }
      std::vector<int> expect;
      std::vector<long> expect_rows(ranks, 0);
      for (int r = 0; r < ranks; ++r) {
        expect.insert(expect.end(), to[r].begin(), to[r].end());
        expect_rows[r] = static_cast<long>(to[r].size());
      }
      ASSERT_EQ(total, static_cast<int>(expect.size())) << ranks << " ranks, rank " << me;
      EXPECT_EQ(rows, expect_rows);
      for (int k = 0; k < total; ++k) ASSERT_EQ(picked(k), expect[k]) << "slot " << k;
      if (ranks == 64 && me == ranks / 2)
        EXPECT_GT(near.size(), 32u) << "more nearby ranks than one pass's flag bits";
      EXPECT_GT(total, 0);
      EXPECT_LT(total, n * (ranks - 1)) << "not every particle goes everywhere";
    }
  }
}
