#pragma once
// How far particles reach into each coarse cell. A pass whose pairs count when
// r < max(R_i, R_j) (the force: either particle's kernel support) must search
// around i out to the largest R_j of any particle whose sphere contains x_i.
// ReachMap holds, per coarse cell (width x width across, x_split fine cells
// along x), an upper bound on that R_j, so a particle searches just past its
// own radius where h varies slowly and far only next to large-h particles.
//
// Build: M(C) = max R_j over coarse cell C; a particle in C reaches every cell
// closer to C than M(C) (a mirror ghost never reaches farther than its
// particle). While the largest reach spans few cells, each cell takes the
// maximum over the cells that reach it, with the exact cell-to-cell distance
// (a ball). Beyond that (h varying by more than ~kBallCells), cells are grouped
// by L(C) = ceil(M(C) / width) into powers of two and each group's M is
// dilated by its bound with separable running maxima (a cube, coarser but
// O(cells * max L) work). No atomics either way. Given an active set, the
// ball is pulled only into the cells that hold an active particle (the only
// places a pass over that set looks up).

#include <utility>
#include <vector>

#include "neighbors/cell_list.hpp"
#include "neighbors/pair_contract.hpp"

namespace ksph {

template <int Dim, class Space>
class ReachMap {
 public:
  using Values = Kokkos::View<double*, typename Space::memory_space>;

  // Device accessor: an upper bound on the radius of any particle whose sphere contains x.
  struct Lookup {
    CellGrid<Dim> g;
    int nc[Dim];
    Values reach;
    KOKKOS_INLINE_FUNCTION int cell(const double (&x)[Dim]) const {
      int idx = 0;
      for (int d = Dim - 1; d >= 0; --d) {
        const int c = d == 0 ? g.coord(x[0], 0) / g.x_split : g.coord(x[d], d);
        idx = idx * nc[d] + c;
      }
      return idx;
    }
    KOKKOS_INLINE_FUNCTION double operator()(const double (&x)[Dim]) const { return reach(cell(x)); }
  };

  // radius(i): the reach of particle i (a device functor). The cell list must
  // be reordered. only: the particles (at x) that will look up (null: every one).
  template <class Radius>
  void build(const CellList<Dim, Space>& cells, const Radius& radius, const CoordView<Dim, Space>& x = {},
             const ActiveSet<Space>* only = nullptr) {
    const CellGrid<Dim> g = cells.grid();
    int nc[Dim];
    int total = 1;
    double width = std::numeric_limits<double>::max();
    for (int d = 0; d < Dim; ++d) {
      nc[d] = d == 0 ? g.n[0] / g.x_split : g.n[d];
      total *= nc[d];
      width = std::min(width, g.extent[d] / nc[d]);
    }
    if (static_cast<int>(cell_max_.extent(0)) < total) {
      cell_max_ = Values("ksph::reach::cell_max", total);
      a_ = Values("ksph::reach::a", total);
      b_ = Values("ksph::reach::b", total);
      reach_ = Values("ksph::reach::reach", total);
    }
    if (static_cast<int>(wanted_.extent(0)) < total) wanted_ = IndexView<Space>("ksph::reach::wanted", total);
    lookup_.g = g;
    for (int d = 0; d < Dim; ++d) lookup_.nc[d] = nc[d];
    lookup_.reach = reach_;
    // the cells a lookup will come from
    const auto wanted = wanted_;
    const bool all = only == nullptr;
    Kokkos::parallel_for(
        "ksph::reach::wanted_zero", Kokkos::RangePolicy<Space>(0, total),
        KOKKOS_LAMBDA(int c) { wanted(c) = all; });
    if (!all) {
      const ActiveSet<Space> act = *only;
      const auto lk = lookup_;
      const auto xs = x;
      Kokkos::parallel_for(
          "ksph::reach::wanted", Kokkos::RangePolicy<Space>(0, act.count), KOKKOS_LAMBDA(int k) {
            const int i = act(k);
            double xi[Dim];
            for (int d = 0; d < Dim; ++d) xi[d] = xs(i, d);
            wanted(lk.cell(xi)) = 1;  // every writer writes 1: no race on the value
          });
    }
    auto M = cell_max_, reach = reach_;
    const auto offsets = cells.offsets();
    const int xs = g.x_split;
    // A coarse cell's fine cells are consecutive along x: one run of slots.
    int max_level = 0;
    Kokkos::parallel_reduce(
        "ksph::reach::cell_max", Kokkos::RangePolicy<Space>(0, total),
        KOKKOS_LAMBDA(int c, int& lmax) {
          const int first = c / nc[0] * g.n[0] + (c % nc[0]) * xs;
          double m = 0.0;
          for (int s = offsets(first); s < offsets(first + xs); ++s) m = math::max(m, radius(s));
          M(c) = m;
          reach(c) = 0.0;
          const int level = static_cast<int>(math::ceil(m / width));
          lmax = level > lmax ? level : lmax;
        },
        Kokkos::Max<int>(max_level));
    if (max_level <= kBallCells) {
      pull_ball(g, nc, max_level, wanted);
      return;
    }
    auto a = a_, b = b_;
    for (int lo = 0, hi = 1;; lo = hi, hi *= 2) {  // levels (lo, hi]; the first group holds 0 and 1
      Kokkos::parallel_for(
          "ksph::reach::group", Kokkos::RangePolicy<Space>(0, total), KOKKOS_LAMBDA(int c) {
            const int level = static_cast<int>(math::ceil(M(c) / width));
            a(c) = (level > lo || lo == 0) && level <= hi ? M(c) : 0.0;
          });
      for (int d = 0; d < Dim; ++d) {
        int stride = 1;
        for (int e = 0; e < d; ++e) stride *= nc[e];
        const int n = nc[d], r = hi;
        const bool periodic = g.periodic[d];
        Kokkos::parallel_for(
            "ksph::reach::dilate", Kokkos::RangePolicy<Space>(0, total), KOKKOS_LAMBDA(int c) {
              const int cd = (c / stride) % n;
              double m = 0.0;
              for (int o = -r; o <= r; ++o) {
                int q = cd + o;
                if (periodic) {
                  q %= n;
                  if (q < 0) q += n;
                } else if (q < 0 || q >= n) {
                  continue;
                }
                m = math::max(m, a(c + (q - cd) * stride));
              }
              b(c) = m;
            });
        std::swap(a, b);
      }
      Kokkos::parallel_for(
          "ksph::reach::merge", Kokkos::RangePolicy<Space>(0, total),
          KOKKOS_LAMBDA(int c) { reach(c) = math::max(reach(c), a(c)); });
      if (hi >= max_level) break;
    }
  }

  const Lookup& lookup() const { return lookup_; }

  static constexpr int kBallCells = 6;

  // reach(C) = max M(C') over the cells C' within L cells whose distance from C is below M(C').
  // (public for nvcc: no device lambda in a private member)
  void pull_ball(const CellGrid<Dim>& g, const int (&nc_)[Dim], int L, const IndexView<Space>& wanted) {
    int nc[Dim];
    double w[Dim];
    int count = 1;
    for (int d = 0; d < Dim; ++d) nc[d] = nc_[d], w[d] = g.extent[d] / nc[d], count *= 2 * L + 1;
    const int total = [&] {
      int t = 1;
      for (int d = 0; d < Dim; ++d) t *= nc[d];
      return t;
    }();
    auto M = cell_max_, reach = reach_;
    Kokkos::parallel_for(
        "ksph::reach::ball", Kokkos::RangePolicy<Space>(0, total), KOKKOS_LAMBDA(int c) {
          if (!wanted(c)) return;
          int cc[Dim];
          for (int d = 0, r = c; d < Dim; ++d) cc[d] = r % nc[d], r /= nc[d];
          double best = M(c);
          for (int o = 0; o < count; ++o) {
            int t = o, idx = 0, stride = 1;
            double d2 = 0.0;
            bool inside = true;
            for (int d = 0; d < Dim; ++d) {
              const int od = t % (2 * L + 1) - L;
              t /= 2 * L + 1;
              int q = cc[d] + od;
              if (g.periodic[d]) {
                q %= nc[d];
                if (q < 0) q += nc[d];
              } else if (q < 0 || q >= nc[d]) {
                inside = false;
              }
              const double gap = (od > 0 ? od - 1 : (od < 0 ? -od - 1 : 0)) * w[d];
              d2 += gap * gap;
              idx += q * stride;
              stride *= nc[d];
            }
            if (!inside) continue;
            const double m = M(idx);
            if (m * m > d2 && m > best) best = m;
          }
          reach(c) = best;
        });
  }

 private:
  Values cell_max_, a_, b_, reach_;
  IndexView<Space> wanted_;
  Lookup lookup_{};
};

}  // namespace ksph
