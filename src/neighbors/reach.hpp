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
// O(cells * max L) work).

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
    Values cell_max;  // the largest radius in each coarse cell (x_split fine cells along x)
    Values row_max;   // and in each row of coarse cells along x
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

  // radius(i): the reach of particle i (a device functor). The cell list must be reordered.
  template <class Radius>
  void build(const CellList<Dim, Space>& cells, const Radius& radius) {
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
    lookup_.g = g;
    for (int d = 0; d < Dim; ++d) lookup_.nc[d] = nc[d];
    lookup_.reach = reach_;
    lookup_.cell_max = cell_max_;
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
    row_max(total / nc[0], nc[0]);
    if (max_level <= kBallCells) {
      push_ball(g, nc, width);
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

  // The largest radius in each row of coarse cells along x (public for nvcc).
  void row_max(int rows, int per_row) {
    if (static_cast<int>(row_max_.extent(0)) < rows) row_max_ = Values("ksph::reach::row_max", rows);
    lookup_.row_max = row_max_;
    auto M = cell_max_, R = row_max_;
    Kokkos::parallel_for(
        "ksph::reach::row_max", Kokkos::RangePolicy<Space>(0, rows), KOKKOS_LAMBDA(int r) {
          double m = 0.0;
          for (int c = r * per_row; c < (r + 1) * per_row; ++c) m = math::max(m, M(c));
          R(r) = m;
        });
  }

  // reach(C) = max M(C') over the cells C' whose distance from C is below M(C'):
  // each C' pushes its M into the cells of its own ball (ceil(M(C') / width)
  // cells each way), so a cell costs its own reach, not the largest one's (the
  // hot centre of a blast no longer makes every cell scan a 13^3 block). A
  // maximum does not depend on the order of the atomics.
  // (public for nvcc: no device lambda in a private member)
  void push_ball(const CellGrid<Dim>& g, const int (&nc_)[Dim], double width) {
    int nc[Dim];
    double w[Dim];
    int total = 1;
    for (int d = 0; d < Dim; ++d) nc[d] = nc_[d], w[d] = g.extent[d] / nc[d], total *= nc[d];
    static_assert(Dim <= 3, "the ball walks at most three axes");
    auto M = cell_max_, reach = reach_;
    Kokkos::parallel_for(
        "ksph::reach::ball", Kokkos::RangePolicy<Space, Kokkos::Schedule<Kokkos::Dynamic>>(0, total),
        KOKKOS_LAMBDA(int c) {
          const double m = M(c);
          if (!(m > 0.0)) return;
          const double m2 = m * m;
          const int L = static_cast<int>(math::ceil(m / width));
          // per axis: the range of offsets (a single 0 beyond Dim), the gap to a cell o away
          int cc[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, n3[3] = {1, 1, 1};
          bool per[3] = {false, false, false};
          double w3[3] = {0.0, 0.0, 0.0};
          for (int d = 0, r = c; d < Dim; ++d) {
            cc[d] = r % nc[d], r /= nc[d];
            lo[d] = -L, hi[d] = L, n3[d] = nc[d], per[d] = g.periodic[d], w3[d] = w[d];
          }
          auto cell_at = [&](int d, int o) {  // -1: outside a walled axis
            int q = cc[d] + o;
            if (per[d]) {
              q %= n3[d];
              if (q < 0) q += n3[d];
            } else if (q < 0 || q >= n3[d]) {
              q = -1;
            }
            return q;
          };
          auto gap2 = [&](int d, int o) {
            const double gp = (o > 0 ? o - 1 : (o < 0 ? -o - 1 : 0)) * w3[d];
            return gp * gp;
          };
          // (the squared distance summed x, y, z; a partial sum never exceeds it, so it prunes)
          for (int oz = lo[2]; oz <= hi[2]; ++oz) {
            const double gz = gap2(2, oz);
            const int qz = cell_at(2, oz);
            if (qz < 0 || !(m2 > gz)) continue;
            for (int oy = lo[1]; oy <= hi[1]; ++oy) {
              const double gy = gap2(1, oy);
              const int qy = cell_at(1, oy);
              if (qy < 0 || !(m2 > gy + gz)) continue;
              const int row = (qz * n3[1] + qy) * n3[0];
              for (int ox = lo[0]; ox <= hi[0]; ++ox) {
                const int qx = cell_at(0, ox);
                if (qx < 0 || !(m2 > (gap2(0, ox) + gy) + gz)) continue;
                const int idx = row + qx;
                if (m > reach(idx)) Kokkos::atomic_fetch_max(&reach(idx), m);
              }
            }
          }
        });
  }

 private:
  Values cell_max_, row_max_, a_, b_, reach_;
  Lookup lookup_{};
};

}  // namespace ksph
