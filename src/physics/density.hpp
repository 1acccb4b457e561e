#pragma once
// Density by kernel summation, rho_i = sum_j m_j W(r_ij, h_i), and the
// smoothing length. Adaptive mode solves rho_i h_i^d = m_i eta^d per particle
// by Newton-Raphson in ln h inside a bracket, bisecting when a step leaves it,
// and gives the grad-h factor Omega_i = 1 + h_i/(d rho_i) d rho_i/d h_i
// (Springel & Hernquist 2002; Price 2012). The same pass measures div v and
// |curl v| when a viscosity switch needs them (compile-time: a run without a
// switch never computes them). Each iteration visits only the particles whose
// h has not converged yet, each with its own search radius.
#include <algorithm>

#include "neighbors/neighbor_loop.hpp"
#include "physics/fluid_views.hpp"

namespace ksph {

// d (-1)^(mirror bit d): the sign a mirror ghost's velocity component d takes.
KOKKOS_FORCEINLINE_FUNCTION Real mirror_sign(int mirror, int d) {
  return ((mirror >> d) & 1) ? Real(-1) : Real(1);
}

template <int Dim, class Space, class K, bool Div, bool Curl>
struct DensityEval {
  static_assert(Div || !Curl, "curl v is measured with div v");
  static constexpr int n_curl = Curl ? (Dim == 3 ? 3 : (Dim == 2 ? 1 : 0)) : 0;
  enum Sum { Rho, DRhoDh, Count, DivV };
  static constexpr int n_sum = 3 + (Div ? 1 : 0) + n_curl;
  static constexpr int n_max = 0;
  static constexpr int n_j = 1 + (Div ? Dim : 0);  // m, then v
  struct I {
    Real h, inv_h;
    Real v[Dim];
  };

  FluidViews<Dim, Space> f;
  IndexView<Space> state;      // 1: iterating, 0: converged, 2: pinned at h_cap
  ScalarView<Space> hlo, hhi;  // Newton bracket; hhi <= 0 means unbounded
  Real eta_d;                  // eta^Dim
  Real h_cap;                  // largest h the box allows (half a periodic box)
  Real tol;
  bool adaptive;

  KOKKOS_INLINE_FUNCTION I load_i(int i) const {
    I iv;
    iv.h = f.h(i);
    iv.inv_h = Real(1) / iv.h;
    for (int d = 0; d < Dim; ++d) iv.v[d] = Div ? f.v(i, d) : Real(0);
    return iv;
  }
  KOKKOS_INLINE_FUNCTION double radius(int, const I& iv) const {
    return K::radius * static_cast<double>(iv.h);
  }
  const Real* j_field(int k) const { return k == 0 ? f.m.data() : f.v.data() + (k - 1) * f.v.stride(1); }

  KOKKOS_FORCEINLINE_FUNCTION void pair(const I& iv, const Real (&jv)[n_j], const Real (&dx)[Dim], Real r2,
                                        int mirror, Real (&sum)[n_sum], Real (&)[1]) const {
    const Real r = math::sqrt(r2);
    const Real q = r * iv.inv_h;
    const Real mj = jv[0];
    sum[Rho] = mj * K::w(q, iv.inv_h);
    sum[DRhoDh] = mj * K::dw_dh(q, iv.inv_h);
    sum[Count] = Real(1);
    if constexpr (Div) {
      const Real F = K::dw_over_r(q, iv.inv_h);  // grad W = F dx
      Real vij[Dim];
      for (int d = 0; d < Dim; ++d) vij[d] = iv.v[d] - mirror_sign(mirror, d) * jv[1 + d];
      Real vdotdx = 0;
      for (int d = 0; d < Dim; ++d) vdotdx += vij[d] * dx[d];
      sum[DivV] = mj * F * vdotdx;
      if constexpr (Curl && Dim == 2) {
        sum[DivV + 1] = mj * F * (vij[0] * dx[1] - vij[1] * dx[0]);
      } else if constexpr (Curl && Dim == 3) {
        sum[DivV + 1] = mj * F * (vij[1] * dx[2] - vij[2] * dx[1]);
        sum[DivV + 2] = mj * F * (vij[2] * dx[0] - vij[0] * dx[2]);
        sum[DivV + 3] = mj * F * (vij[0] * dx[1] - vij[1] * dx[0]);
      }
    }
  }

  KOKKOS_INLINE_FUNCTION void store(int i, const SumsOf<DensityEval>& acc, Real omega) const {
    const Real rho = acc.sum[Rho];
    f.rho(i) = rho;
    f.nnb(i) = acc.sum[Count] - Real(1);  // not counting the particle itself
    if (adaptive) f.omega(i) = omega;
    if constexpr (Div) {
      const Real norm = Real(-1) / (omega * rho);
      f.divv(i) = norm * acc.sum[DivV];
      if constexpr (Curl) {
        Real c2 = 0;
        for (int k = 0; k < n_curl; ++k) c2 += acc.sum[DivV + 1 + k] * acc.sum[DivV + 1 + k];
        f.curlv(i) = math::fabs(norm) * math::sqrt(c2);
      }
    }
  }

  KOKKOS_INLINE_FUNCTION void finish(int i, const I& iv, const SumsOf<DensityEval>& acc) const {
    if (!adaptive) {
      store(i, acc, Real(1));
      state(i) = 0;
      return;
    }
    const Real h = iv.h;
    Real hd = 1;
    for (int d = 0; d < Dim; ++d) hd *= h;
    const Real rho = acc.sum[Rho], drho_dh = acc.sum[DRhoDh];
    const Real rho_h = f.m(i) * eta_d / hd;  // density the h-rho relation wants at this h
    const Real omega = Real(1) + h / (Real(Dim) * rho) * drho_dh;
    // Newton on F(ln h) = ln(rho / rho_h), F' = d Omega: from too small an h
    // (only the particle itself in reach) a step still grows h by ~2x, where
    // Newton on rho - rho_h would creep up by ~h/d.
    const Real F = math::log(rho / rho_h);
    if (F < Real(0))
      hlo(i) = h;  // h is too small
    else
      hhi(i) = h;
    Real h_new = h * math::exp(-F / (Real(Dim) * omega));
    const bool newton = omega > Real(0) && math::is_finite(h_new);
    store(i, acc, omega);  // the sums at the h just used, also when h moves on
    // converged when the Newton step is below the tolerance (tested first: a
    // step below the rounding of h, as in float, must not count as a bad step)
    if (newton && math::fabs(h_new - h) <= tol * h) {
      state(i) = 0;
      return;
    }
    const Real lo = hlo(i), up = hhi(i);
    if (!(newton && h_new > lo && (up <= Real(0) || h_new < up)))
      h_new = up <= Real(0) ? Real(2) * h : (lo > Real(0) ? math::sqrt(lo * up) : Real(0.5) * up);
    if (math::fabs(h_new - h) <= tol * h) {  // the bracket has closed
      state(i) = 0;
    } else if (h_new >= h_cap) {
      state(i) = h >= h_cap ? 2 : 1;  // the box cannot hold a larger support
      f.h(i) = h_cap;
    } else {
      f.h(i) = h_new;
    }
  }
};

struct DensityReport {
  int iterations = 0;
  int unconverged = 0;       // still iterating after the iteration limit
  int pinned = 0;            // stopped at the largest h the box allows
  long particle_visits = 0;  // sum over iterations of the particles visited
};

// Solves for density and h on a binned, reordered particle set.
template <int Dim, class Space>
class DensitySolver {
 public:
  template <class K, bool Div, bool Curl, LoopShape Shape = DefaultShapes<Space>::density>
  DensityReport solve(const ParticleSet<Dim, Space>& ps, const CellList<Dim, Space>& cells, bool adaptive,
                      double eta, double tol, int max_iter, double h_cap,
                      const ActiveSet<Space>* only = nullptr) {
    const int n = static_cast<int>(ps.size());
    if (state_.extent(0) < ps.size()) {
      state_ = IndexView<Space>("ksph::density::state", n);
      list_ = IndexView<Space>("ksph::density::active", n);
      if (adaptive) {
        hlo_ = ScalarView<Space>("ksph::density::hlo", n);
        hhi_ = ScalarView<Space>("ksph::density::hhi", n);
      }
    }
    auto state = state_;
    auto hlo = hlo_, hhi = hhi_;
    // `only`: the particles to solve (the rest keep their h and density)
    const bool subset = only != nullptr;
    Kokkos::parallel_for(
        "ksph::density::init", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
          state(i) = subset ? 0 : 1;
          if (adaptive) hlo(i) = 0.0, hhi(i) = 0.0;
        });
    ActiveSet<Space> active = ActiveSet<Space>::all(n);
    if (only) {
      active = *only;
      Kokkos::parallel_for(
          "ksph::density::init_active", Kokkos::RangePolicy<Space>(0, active.count),
          KOKKOS_LAMBDA(int k) { state(active(k)) = 1; });
    }
    double eta_d = 1.0;
    for (int d = 0; d < Dim; ++d) eta_d *= eta;
    const DensityEval<Dim, Space, K, Div, Curl> ev{FluidViews<Dim, Space>::from(ps),
                                                   state,
                                                   hlo,
                                                   hhi,
                                                   static_cast<Real>(eta_d),
                                                   static_cast<Real>(h_cap),
                                                   static_cast<Real>(tol),
                                                   adaptive};
    DensityReport rep;
    if (track_swept_h_ && swept_.extent(0) < ps.size()) swept_ = ScalarView<Space>("ksph::density::swept", n);
    for (int it = 0; it < (adaptive ? max_iter : 1); ++it) {
      if (track_swept_h_) note_swept_h(ps, active, it == 0);
      for_each_neighbor<Shape>("ksph::density", cells, ps.position(), ev, active);
      ++rep.iterations;
      rep.particle_visits += active.count;
      active = still_iterating(n);
      if (active.count == 0) break;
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

  // Keep each particle's largest h of every sweep, not only the converged one
  // (several ranks: an iterate may search wider than the final h, and the halo must hold it).
  void track_swept_h(bool on) { track_swept_h_ = on; }
  // Per particle the last solve solved (when tracked): the largest h it searched
  // with (the final h may be larger). Other entries are left over from earlier solves.
  const ScalarView<Space>& swept_h() const { return swept_; }

  // (public for nvcc)
  void note_swept_h(const ParticleSet<Dim, Space>& ps, const ActiveSet<Space>& active, bool first) {
    const auto h = ps.scalar(Scalar::SmoothingLength);
    const auto swept = swept_;
    Kokkos::parallel_for(
        "ksph::density::swept", Kokkos::RangePolicy<Space>(0, active.count), KOKKOS_LAMBDA(int k) {
          const int i = active(k);
          if (first || h(i) > swept(i)) swept(i) = h(i);
        });
  }

  // The particles still iterating, in slot order (public for nvcc).
  ActiveSet<Space> still_iterating(int n) {
    auto state = state_;
    auto list = list_;
    int count = 0;
    Kokkos::parallel_scan(
        "ksph::density::compact", Kokkos::RangePolicy<Space>(0, n),
        KOKKOS_LAMBDA(int i, int& sum, bool final) {
          if (state(i) != 1) return;
          if (final) list(sum) = i;
          ++sum;
        },
        count);
    ActiveSet<Space> a;
    a.list = list;
    a.count = count;
    return a;
  }

 private:
  IndexView<Space> state_, list_;
  ScalarView<Space> hlo_, hhi_, swept_;
  bool track_swept_h_ = false;
};

}  // namespace ksph
