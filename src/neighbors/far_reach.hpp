#pragma once
// The exact search radius of a pass whose pairs count when r < max(R_i, R_j)
// (the force: either particle's kernel support): the larger of R_i and the
// largest R_j of the particles whose sphere holds x_i.
//
// The reach map (neighbors/reach.hpp) bounds that per coarse cell, which is
// loose where R grows across a cell or two: on a 3D Sedov blast the dense
// shell beside the hot centre searched out to the centre's support, 12.6
// candidates per force neighbour against 3.5 for the density. One cheap
// gather over the reach map's windows finds the radius per particle (a max of
// R_j over the j with r < R_j, no pair arithmetic; about a tenth of a force
// pair per candidate), and the force pass then sweeps just that sphere. (A
// scalar walk that skips the chunks of slots that cannot raise the maximum
// read far fewer slots but measured slower than this vector sweep.)
#include "neighbors/neighbor_loop.hpp"
#include "neighbors/reach.hpp"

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
  KOKKOS_INLINE_FUNCTION void finish(int i, const I& iv, const SumsOf<FarReachEval>& acc) const {
    constexpr Real pad = Real(1) + Real(sizeof(Real) == sizeof(double) ? 2e-15 : 1e-6);  // ~8 ulp
    out(i) = (acc.max[0] > iv.R ? acc.max[0] : iv.R) * pad;
  }
};

// The far radius of the particles in `active` (the others keep their value),
// with j's radius scale * h_j. Particles in cell order; `reach` built for scale * h.
template <LoopShape Shape, int Dim, class Space>
void far_reach(const CellList<Dim, Space>& cells, const CoordView<Dim, Space>& x, const ScalarView<Space>& h,
               double scale, const ReachMap<Dim, Space>& reach, const ActiveSet<Space>& active,
               const ScalarView<Space>& out) {
  const FarReachEval<Dim, Space> ev{x, h, static_cast<Real>(scale), reach.lookup(), out};
  static_assert(Shape == LoopShape::TeamWindows || is_host_space<Space>, "a CPU shape on a host space");
  for_each_neighbor<Shape>("ksph::far_reach", cells, x, ev, active);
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
  using Eval = FarReachEval<Dim, Space>;
  const Eval ev{x, h, static_cast<Real>(scale), reach.lookup(), out};
  if (n == 0) return;
  if (!cells.reordered()) throw std::logic_error("ksph::far_reach_ahead: particles not in cell order");
  detail::run_host_ahead("ksph::far_reach_ahead", detail::LoopData<Dim, Space, Eval>(cells, x, ev), ev, n);
}

}  // namespace ksph
