#pragma once
// The exact search radius of a pass whose pairs count when r < max(R_i, R_j)
// (the force: either particle's kernel support): the larger of R_i and the
// largest R_j of the particles whose sphere holds x_i.
//
// The reach map (neighbors/reach.hpp) bounds that per coarse cell, which is
// loose where R grows across a cell or two: on a 3D Sedov blast the dense
// shell beside the hot centre searched out to the centre's support, 12.6
// candidates per force neighbour against 3.5 for the density. One cheap
// pass finds the radius per particle (a max of R_j over the j with r < R_j,
// no pair arithmetic), and the force pass then sweeps just that sphere. On a
// GPU the pass sweeps every candidate within the bound; on CPUs it walks the
// reach map's coarse cells and sweeps only those whose largest radius could
// raise the maximum (detail::ReachWalk: 0.95x the wall of a Sedov 3D run
// against the sweep, which read every candidate within the bound. A walk that
// skipped chunks of slots by their own maxima measured slower than the sweep.)
#include <stdexcept>
#include <string>

#include "neighbors/neighbor_loop.hpp"
#include "neighbors/reach.hpp"

#if defined(KSPH_OMP_SIMD) && !defined(__CUDA_ARCH__) && !defined(__HIP_DEVICE_COMPILE__)
#define KSPH_PRAGMA(x) _Pragma(#x)
#define KSPH_SIMD_MAX(v) KSPH_PRAGMA(omp simd reduction(max : v))
#else
#define KSPH_SIMD_MAX(v)
#endif

namespace ksph {

// R_j = scale * h_j. out(i) = max(R_i, max over j with r_ij < R_j of R_j),
// widened by a few units of round-off so that a pair at exactly r = R_j in the
// pass's own arithmetic is still inside.
template <int Dim, class Space>
struct FarReachEval {
  static constexpr int n_sum = 1, n_max = 1, n_j = 1;
  struct I {
    Real R;
    double search;
  };
  CoordView<Dim, Space> x;
  ScalarView<Space> h;
  Real scale;
  typename ReachMap<Dim, Space>::Lookup reach;
  ScalarView<Space> out;

  KOKKOS_INLINE_FUNCTION I load_i(int i) const {
    double xi[Dim];
    for (int d = 0; d < Dim; ++d) xi[d] = x(i, d);
    const Real R = scale * h(i);
    return I{R, math::max(static_cast<double>(R), reach(xi))};
  }
  KOKKOS_INLINE_FUNCTION double radius(int, const I& iv) const { return iv.search; }
  const Real* j_field(int) const { return h.data(); }
  KOKKOS_FORCEINLINE_FUNCTION void pair(const I&, const Real (&jv)[1], const Real (&)[Dim], Real r2, int,
                                        Real (&sum)[1], Real (&mx)[1]) const {
    const Real Rj = scale * jv[0];
    sum[0] = Real(0);
    mx[0] = r2 < Rj * Rj ? Rj : Kokkos::reduction_identity<Real>::max();
  }
  static constexpr Real pad = Real(1) + Real(sizeof(Real) == sizeof(double) ? 2e-15 : 1e-6);  // ~8 ulp
  KOKKOS_INLINE_FUNCTION void finish(int i, const I& iv, const SumsOf<FarReachEval>& acc) const {
    out(i) = (acc.max[0] > iv.R ? acc.max[0] : iv.R) * pad;
  }
};

namespace detail {

// One particle's far radius by a walk over the reach map's coarse cells
// within its bound: a row of cells, then a cell, is swept only when its
// largest radius M exceeds both the distance to it and the largest R_j found
// so far, so next to a blast's hot centre the dense gas's own cells are
// skipped and only the few cells of large-h particles are read (a sweep of
// the whole bound read them all: 18 % of a Sedov 3D run). The pair test is
// the sweep's (FarReachEval::pair under its mask), so the radius is the same
// bit for bit; a maximum does not depend on the order of the cells.
// ahead: only the j the half shell pairs with i from i's side (half_shell_begin's order).
template <int Dim>
struct ReachWalk {
  const CellGrid<Dim>& g;
  const int* nc;
  const double* cell_max;
  const double* row_max;
  const int* offsets;
  const Coord* const* xp;
  const Real* h;
  Real scale, R2;  // R2: the sweep's mask, the bound squared
  double bound2, eps;
  bool ahead, walls;  // walls: on any axis (mirror images)
  int i, ci[Dim];     // the particle, its cell (ahead)
  double cw[Dim];     // coarse cell widths
  AxisImage im[Dim][3];
  int nim[Dim];
  double shift[Dim], sign[Dim];
  Real best;

  // the gap between a point and [a, a + w] along one axis
  static double gap(double centre, double a, double w) {
    return centre < a ? a - centre : (centre > a + w ? centre - (a + w) : 0.0);
  }
  // order: +1 the cells lie ahead of i, -1 behind, 0 not decided yet (i's own rows); mirror: bits so far
  template <int D>
  void walk(double perp2, int rest, int order, int mirror) {
    if constexpr (D == 0) {
      const double rm = row_max[rest];  // no cell of the row holds a larger radius
      if (!(rm > best) || !(rm * rm > perp2)) return;
      const double half = math::sqrt(math::min(rm * rm, bound2) - perp2) + eps;
      const int xs = g.x_split;
      for (int t = 0; t < nim[0]; ++t) {
        const AxisImage& m = im[0][t];
        const bool all = !ahead || (mirror | m.mirror);  // a mirror window is swept whole
        const int o = order != 0 ? order : (m.wrap > 0 ? 1 : (m.wrap < 0 ? -1 : 0));
        if (!all && o < 0) continue;
        shift[0] = m.add, sign[0] = m.sign;
        const double centre = m.sign < 0.0 ? m.add : -m.add;
        const int a = math::max(m.c0 / xs, static_cast<int>(math::floor((centre - half - g.lo[0]) / cw[0])));
        const int b = math::min(m.c1 / xs, static_cast<int>(math::floor((centre + half - g.lo[0]) / cw[0])));
        for (int cx = a; cx <= b; ++cx) {
          const double M = cell_max[rest * nc[0] + cx];
          if (!(M > best)) continue;
          const double gx = math::max(0.0, gap(centre, g.lo[0] + cx * cw[0], cw[0]) - eps);
          if (!(M * M > perp2 + gx * gx)) continue;
          const int first = rest * g.n[0] + cx * xs;
          const int begin = offsets[first], end = offsets[first + xs];
          sweep(!all && o == 0 ? math::max(begin, i + 1) : begin, end);
        }
      }
    } else {
      for (int t = 0; t < nim[D]; ++t) {
        const AxisImage& m = im[D][t];
        const int mir = mirror | m.mirror;
        shift[D] = m.add, sign[D] = m.sign;
        const double centre = m.sign < 0.0 ? m.add : -m.add;
        for (int c = m.c0; c <= m.c1; ++c) {
          int o = order;
          if (ahead && !mir && o == 0) {
            const int img = c + m.wrap * g.n[D];
            o = img > ci[D] ? 1 : (img < ci[D] ? -1 : 0);
            if (o < 0 && !walls) continue;  // (with walls an axis below may still mirror these cells)
          }
          const double gd = math::max(0.0, gap(centre, g.lo[D] + c * cw[D], cw[D]) - eps);
          const double p2 = perp2 + gd * gd;
          if (p2 >= bound2) continue;
          walk<D - 1>(p2, rest * g.n[D] + c, o, mir);
        }
      }
    }
  }
  void sweep(int b, int e) {
    const Real* hp = h;
    const Real sc = scale, r2max = R2;
    double sh[Dim], sg[Dim];
    const Coord* lx[Dim];
    for (int d = 0; d < Dim; ++d) sh[d] = shift[d], sg[d] = sign[d], lx[d] = xp[d];
    Real mx = best;
    KSPH_SIMD_MAX(mx)
    for (int j = b; j < e; ++j) {
      Real r2 = 0;
      for (int d = 0; d < Dim; ++d) {
        const Real dx = static_cast<Real>(sh[d] + sg[d] * lx[d][j]);
        r2 += dx * dx;
      }
      const Real Rj = sc * hp[j];
      const Real c = r2 < r2max && r2 < Rj * Rj ? Rj : Real(0);
      mx = c > mx ? c : mx;
    }
    best = mx;
  }
};

// The far radius of particles which(0 .. count-1) by ReachWalk, on a host space.
template <int Dim, class Space>
void walk_far_reach(const char* name, const CellList<Dim, Space>& cells, const CoordView<Dim, Space>& x,
                    const ScalarView<Space>& h, double scale, const ReachMap<Dim, Space>& reach,
                    const ActiveSet<Space>& which, bool ahead, const ScalarView<Space>& out) {
  static_assert(is_host_space<Space>, "the walk runs on host spaces");
  if (which.count == 0) return;
  if (!cells.reordered()) throw std::logic_error(std::string(name) + ": particles not in cell order");
  const FarReachEval<Dim, Space> ev{x, h, static_cast<Real>(scale), reach.lookup(), out};
  const auto L = reach.lookup();
  const auto offsets = cells.offsets();
  const CellGrid<Dim> g = L.g;
  bool walls = false;  // on any axis (mirror images)
  double cw[Dim];      // coarse cell widths
  for (int d = 0; d < Dim; ++d) walls = walls || g.wall[d], cw[d] = (d == 0 ? g.x_split : 1) / g.inv_cell[d];
  using Policy = Kokkos::RangePolicy<Space, Kokkos::Schedule<Kokkos::Dynamic>>;
  Kokkos::parallel_for(name, Policy(0, which.count, Kokkos::ChunkSize(16)), [=](int k) {
    const int i = which(k);
    const auto iv = ev.load_i(i);
    double xi[Dim];
    const Coord* xp[Dim];
    for (int d = 0; d < Dim; ++d) xi[d] = x(i, d), xp[d] = &x(0, d);
    ReachWalk<Dim> w{g,
                     L.nc,
                     L.cell_max.data(),
                     L.row_max.data(),
                     offsets.data(),
                     xp,
                     h.data(),
                     ev.scale,
                     static_cast<Real>(iv.search * iv.search)};
    w.bound2 = iv.search * iv.search;
    w.eps = 1e-12 * (g.width + iv.search);
    w.ahead = ahead;
    w.walls = walls;
    w.i = i;
    for (int d = 0; d < Dim; ++d) w.cw[d] = cw[d], w.ci[d] = g.coord(xi[d], d);
    w.best = iv.R;
    if (iv.search > iv.R) {
      for (int d = 0; d < Dim; ++d) {
        w.nim[d] = axis_images(g, d, xi[d], iv.search + w.eps, w.im[d]);
        for (int t = 0; t < w.nim[d]; ++t) w.im[d][t].add += xi[d];  // the shift x_i + add
      }
      w.template walk<Dim - 1>(0.0, 0, 0, 0);
    }
    out(i) = w.best * FarReachEval<Dim, Space>::pad;
  });
}

}  // namespace detail

// The far radius of the particles in `active` (the others keep their value),
// with j's radius scale * h_j. Particles in cell order; `reach` built for scale * h.
// CPU shapes walk the reach map's cells (detail::ReachWalk); a GPU's teams sweep
// every candidate within the bound.
template <LoopShape Shape, int Dim, class Space>
void far_reach(const CellList<Dim, Space>& cells, const CoordView<Dim, Space>& x, const ScalarView<Space>& h,
               double scale, const ReachMap<Dim, Space>& reach, const ActiveSet<Space>& active,
               const ScalarView<Space>& out) {
  static_assert(Shape == LoopShape::TeamWindows || is_host_space<Space>, "a CPU shape on a host space");
  if constexpr (Shape == LoopShape::TeamWindows) {
    const FarReachEval<Dim, Space> ev{x, h, static_cast<Real>(scale), reach.lookup(), out};
    for_each_neighbor<Shape>("ksph::far_reach", cells, x, ev, active);
  } else {
    detail::walk_far_reach("ksph::far_reach", cells, x, h, scale, reach, active, false, out);
  }
}

// The radius a half shell over all n particles needs (neighbors/shape_half_shell.hpp):
// the largest R_j over the j it pairs with i from i's side only, the ones ahead
// of i. A pair with j behind i is swept from j, whose own radius covers R_i
// that way, so about half the candidates suffice. Only for a half shell that
// runs with slabs: its gather-style fallback needs far_reach().
template <int Dim, class Space>
void far_reach_ahead(const CellList<Dim, Space>& cells, const CoordView<Dim, Space>& x,
                     const ScalarView<Space>& h, double scale, const ReachMap<Dim, Space>& reach, int n,
                     const ScalarView<Space>& out) {
  static_assert(is_host_space<Space>, "the half shell runs on host spaces only");
  detail::walk_far_reach("ksph::far_reach_ahead", cells, x, h, scale, reach, ActiveSet<Space>::all(n), true,
                         out);
}

}  // namespace ksph
