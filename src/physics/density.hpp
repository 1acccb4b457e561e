#pragma once
// Density by kernel summation, rho_i = sum_j m_j W(r_ij, h_i), and the
// smoothing length. Adaptive mode solves rho_i h_i^d = m_i eta^d per particle
// by Newton-Raphson inside a bracket, bisecting when a Newton step leaves it,
// and gives the grad-h factor Omega_i = 1 + h_i/(d rho_i) d rho_i/d h_i
// (Springel & Hernquist 2002; Price 2012). The same pass measures div v and
// |curl v| when a viscosity switch needs them.
#include <cstdio>

#include "neighbors/neighbor_loop.hpp"
#include "physics/fluid_views.hpp"

namespace ksph {

template <int Dim>
struct DensityAcc {
  double rho = 0, drho_dh = 0, nnb = 0, divv = 0;
  double curl[3] = {0, 0, 0};
};

template <int Dim, class Space, class K>
struct DensityPair {
  using value_type = DensityAcc<Dim>;
  FluidViews<Dim, Space> f;
  IndexView<Space> state;      // 1: iterating, 0: converged, 2: pinned at h_cap
  ScalarView<Space> hlo, hhi;  // Newton bracket; hhi <= 0 means unbounded
  double eta_d;                // eta^Dim
  double h_cap;                // largest h the current cell grid can serve
  double tol;
  bool adaptive, need_div, need_curl;

  KOKKOS_INLINE_FUNCTION bool active(int i) const { return state(i) == 1; }

  KOKKOS_INLINE_FUNCTION void interact(int i, int j, const double (&dx)[Dim], double r2, int mirror,
                                       value_type& acc) const {
    const double hi = f.h(i);
    if (r2 >= K::radius * K::radius * hi * hi) return;
    const double inv_h = 1.0 / hi;
    const double r = math::sqrt(r2);
    const double q = r * inv_h;
    const double mj = f.m(j);
    acc.rho += mj * K::w(q, inv_h);
    acc.drho_dh += mj * K::dw_dh(q, inv_h);
    acc.nnb += 1.0;
    if (need_div && r2 > 0.0) {
      const double F = K::dw(q, inv_h) / r;  // grad W = F dx
      double vij[Dim];
      for (int d = 0; d < Dim; ++d) {
        const double vj = ((mirror >> d) & 1) ? -f.v(j, d) : f.v(j, d);
        vij[d] = f.v(i, d) - vj;
      }
      double vdotdx = 0.0;
      for (int d = 0; d < Dim; ++d) vdotdx += vij[d] * dx[d];
      acc.divv += mj * F * vdotdx;
      if (need_curl) {
        if constexpr (Dim == 2) {
          acc.curl[0] += mj * F * (vij[0] * dx[1] - vij[1] * dx[0]);
        } else if constexpr (Dim == 3) {
          acc.curl[0] += mj * F * (vij[1] * dx[2] - vij[2] * dx[1]);
          acc.curl[1] += mj * F * (vij[2] * dx[0] - vij[0] * dx[2]);
          acc.curl[2] += mj * F * (vij[0] * dx[1] - vij[1] * dx[0]);
        }
      }
    }
  }

  KOKKOS_INLINE_FUNCTION void store(int i, const value_type& acc, double omega) const {
    f.rho(i) = acc.rho;
    f.nnb(i) = acc.nnb - 1.0;  // not counting the particle itself
    if (adaptive) f.omega(i) = omega;
    if (need_div) {
      const double norm = -1.0 / (omega * acc.rho);
      f.divv(i) = norm * acc.divv;
      if (need_curl)
        f.curlv(i) = math::fabs(norm) * math::sqrt(acc.curl[0] * acc.curl[0] + acc.curl[1] * acc.curl[1] +
                                                   acc.curl[2] * acc.curl[2]);
    }
  }

  KOKKOS_INLINE_FUNCTION void finish(int i, const value_type& acc) const {
    if (!adaptive) {
      store(i, acc, 1.0);
      state(i) = 0;
      return;
    }
    const double h = f.h(i);
    double hd = 1.0;
    for (int d = 0; d < Dim; ++d) hd *= h;
    const double rho_h = f.m(i) * eta_d / hd;  // density the h-rho relation wants at this h
    const double fun = acc.rho - rho_h;
    const double dfun = acc.drho_dh + Dim * rho_h / h;
    // f(h) < 0 means h is too small.
    if (fun < 0.0)
      hlo(i) = h;
    else
      hhi(i) = h;
    double h_new = h - fun / dfun;
    const double lo = hlo(i), up = hhi(i);
    const bool in_bracket = dfun > 0.0 && h_new > lo && (up <= 0.0 || h_new < up) && math::is_finite(h_new);
    if (!in_bracket) h_new = up > 0.0 ? 0.5 * (lo + up) : 2.0 * h;
    const double omega = 1.0 + h / (Dim * acc.rho) * acc.drho_dh;
    store(i, acc, omega);  // the sums at the h just used, also when h moves on
    if (math::fabs(h_new - h) <= tol * h) {
      state(i) = 0;
    } else if (h_new >= h_cap) {
      // the grid cannot see further: the caller grows the grid and solves again
      if (h >= h_cap) state(i) = 2;
      f.h(i) = h_cap;
    } else {
      f.h(i) = h_new;
    }
  }
};

struct DensityReport {
  int iterations = 0;
  int unconverged = 0;  // still iterating after the iteration limit
  int pinned = 0;       // stopped at the grid's largest h: grow the grid and solve again
};

// Solves for density and h on a binned (and reordered) particle set.
template <int Dim, class Space>
class DensitySolver {
 public:
  template <class K>
  DensityReport solve(const ParticleSet<Dim, Space>& ps, const CellList<Dim, Space>& cells, bool adaptive,
                      double eta, double tol, int max_iter, bool need_div, bool need_curl) {
    const int n = static_cast<int>(ps.size());
    if (state_.extent(0) < ps.size()) {
      state_ = IndexView<Space>("ksph::density::state", n);
      if (adaptive) {
        hlo_ = ScalarView<Space>("ksph::density::hlo", n);
        hhi_ = ScalarView<Space>("ksph::density::hhi", n);
      }
    }
    auto state = state_;
    auto hlo = hlo_, hhi = hhi_;
    Kokkos::parallel_for(
        "ksph::density::init", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
          state(i) = 1;
          if (adaptive) hlo(i) = 0.0, hhi(i) = 0.0;
        });
    double eta_d = 1.0;
    for (int d = 0; d < Dim; ++d) eta_d *= eta;
    DensityPair<Dim, Space, K> pair{FluidViews<Dim, Space>::from(ps), state, hlo,      hhi,      eta_d,
                                    cells.grid().radius / K::radius,  tol,   adaptive, need_div, need_curl};
    DensityReport rep;
    for (int it = 0; it < (adaptive ? max_iter : 1); ++it) {
      for_each_neighbor("ksph::density", cells, ps.position(), pair);
      ++rep.iterations;
      int left = 0;
      Kokkos::parallel_reduce(
          "ksph::density::count", Kokkos::RangePolicy<Space>(0, n),
          KOKKOS_LAMBDA(int i, int& c) { c += state(i) == 1; }, left);
      if (left == 0) break;
    }
    Kokkos::parallel_reduce(
        "ksph::density::report", Kokkos::RangePolicy<Space>(0, n),
        KOKKOS_LAMBDA(int i, int& unconv, int& pin) {
          unconv += state(i) == 1;
          pin += state(i) == 2;
        },
        rep.unconverged, rep.pinned);
    return rep;
  }

 private:
  IndexView<Space> state_;
  ScalarView<Space> hlo_, hhi_;
};

}  // namespace ksph
