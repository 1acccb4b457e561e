#pragma once
// Accelerations and thermal rates: the grad-h pressure force (Price 2012,
// eq. 93), artificial viscosity in the signal-velocity form (Monaghan 1997, as
// Phantom writes it: q = -rho alpha v_sig (v_ij . r_hat) / 2 for approaching
// pairs) or the classic Monaghan & Gingold (1983) Pi_ij of the seed report,
// the Balsara (1995) shear limiter, and artificial conductivity on u (Price
// 2008). Every pair term is antisymmetric, so momentum is conserved to round-off.
#include "physics/eos.hpp"
#include "physics/iad.hpp"

namespace ksph {

template <int Dim>
struct ForceAcc {
  double a[Dim] = {};
  double du_adiabatic = 0, du_visc = 0, du_cond = 0, vsig = 0;
};

struct ForceSettings {
  Viscosity viscosity;
  double alpha, beta, alpha_u;
  bool alpha_field, balsara, conduction, grad_h, iad;
  Formulation form;
  double gamma;
};

template <int Dim, class Space, class K>
struct ForcePair : AllParticles {
  using value_type = ForceAcc<Dim>;
  FluidViews<Dim, Space> f;
  ForceSettings s;
  TensorView<Dim, Space> C;  // IAD matrices (iad only)
  IndexView<Space> singular;
  VectorView<Dim, Space> a_out;
  ScalarView<Space> rate_out;

  KOKKOS_INLINE_FUNCTION double balsara(int k) const {
    const double dv = math::fabs(f.divv(k));
    return dv / (dv + f.curlv(k) + 1e-4 * f.c(k) / f.h(k));
  }
  KOKKOS_INLINE_FUNCTION double alpha_of(int k) const {
    double a = s.alpha_field ? f.alpha(k) : s.alpha;
    return s.balsara ? a * balsara(k) : a;
  }
  // grad W for particle k's smoothing length: kernel gradient, or IAD (a mirror
  // ghost's matrix is its source's, reflected: entries (a, b) flip sign when
  // exactly one of the axes a, b is mirrored).
  KOKKOS_INLINE_FUNCTION void gradient(int k, int mirror, const double (&dx)[Dim], double r, double Fk,
                                       double Wk, double (&g)[Dim]) const {
    if (s.iad && singular(k) == 0) {
      for (int a = 0; a < Dim; ++a) {
        double sum = 0.0;
        for (int b = 0; b < Dim; ++b) {
          const bool flip = (((mirror >> a) ^ (mirror >> b)) & 1) != 0;
          sum += (flip ? -1.0 : 1.0) * C(k, a * Dim + b) * dx[b];
        }
        g[a] = -Wk * sum;
      }
    } else {
      for (int a = 0; a < Dim; ++a) g[a] = Fk * dx[a] / r;
    }
  }

  KOKKOS_INLINE_FUNCTION void interact(int i, int j, const double (&dx)[Dim], double r2, int mirror,
                                       value_type& acc) const {
    if (r2 == 0.0) return;
    const double hi = f.h(i), hj = f.h(j);
    const double R2 = K::radius * K::radius;
    const bool in_i = r2 < R2 * hi * hi, in_j = r2 < R2 * hj * hj;
    if (!in_i && !in_j) return;
    const double r = math::sqrt(r2);
    const double inv_hi = 1.0 / hi, inv_hj = 1.0 / hj;
    const double Fi = in_i ? K::dw(r * inv_hi, inv_hi) : 0.0;
    const double Fj = in_j ? K::dw(r * inv_hj, inv_hj) : 0.0;
    double Wi = 0.0, Wj = 0.0;
    if (s.iad) {
      Wi = in_i ? K::w(r * inv_hi, inv_hi) : 0.0;
      Wj = in_j ? K::w(r * inv_hj, inv_hj) : 0.0;
    }
    double gi[Dim], gj[Dim];
    gradient(i, 0, dx, r, Fi, Wi, gi);
    gradient(j, mirror, dx, r, Fj, Wj, gj);

    double vij[Dim], vdotr = 0.0, vgi = 0.0, vgj = 0.0;
    for (int d = 0; d < Dim; ++d) {
      const double vj = ((mirror >> d) & 1) ? -f.v(j, d) : f.v(j, d);
      vij[d] = f.v(i, d) - vj;
      vdotr += vij[d] * dx[d];
      vgi += vij[d] * gi[d];
      vgj += vij[d] * gj[d];
    }
    vdotr /= r;

    const double rhoi = f.rho(i), rhoj = f.rho(j), Pi = f.P(i), Pj = f.P(j), ci = f.c(i), cj = f.c(j);
    const double omi = s.grad_h ? f.omega(i) : 1.0, omj = s.grad_h ? f.omega(j) : 1.0;
    double qi = 0.0, qj = 0.0, Pi_classic = 0.0;
    if (vdotr < 0.0) {
      if (s.viscosity == Viscosity::SignalVelocity) {
        qi = -0.5 * rhoi * (alpha_of(i) * ci - s.beta * vdotr) * vdotr;
        qj = -0.5 * rhoj * (alpha_of(j) * cj - s.beta * vdotr) * vdotr;
      } else if (s.viscosity == Viscosity::Classic) {
        const double hbar = 0.5 * (hi + hj);
        const double mu = hbar * vdotr * r / (r2 + 0.01 * hbar * hbar);
        Pi_classic = (-0.5 * (alpha_of(i) + alpha_of(j)) * 0.5 * (ci + cj) * mu + s.beta * mu * mu) /
                     (0.5 * (rhoi + rhoj));
      }
    }
    const double mj = f.m(j);
    const double pre_i = (Pi + qi) / (omi * rhoi * rhoi), pre_j = (Pj + qj) / (omj * rhoj * rhoj);
    for (int d = 0; d < Dim; ++d)
      acc.a[d] -= mj * (pre_i * gi[d] + pre_j * gj[d] + 0.5 * Pi_classic * (gi[d] + gj[d]));
    acc.du_adiabatic += mj * Pi / (omi * rhoi * rhoi) * vgi;
    acc.du_visc += mj * (qi / (omi * rhoi * rhoi) * vgi + 0.25 * Pi_classic * (vgi + vgj));
    if (s.conduction) {
      const double rhobar = 0.5 * (rhoi + rhoj);
      const double vsig_u = math::sqrt(math::fabs(Pi - Pj) / rhobar);
      acc.du_cond += mj * s.alpha_u * vsig_u * (f.u(i) - f.u(j)) / rhobar * 0.5 * (Fi / omi + Fj / omj);
    }
    const double vsig = ci + cj - 2.0 * (vdotr < 0.0 ? vdotr : 0.0);
    acc.vsig = vsig > acc.vsig ? vsig : acc.vsig;
  }

  KOKKOS_INLINE_FUNCTION void finish(int i, const value_type& acc) const {
    for (int d = 0; d < Dim; ++d) a_out(i, d) = acc.a[d];
    if (s.form == Formulation::Energy) {
      rate_out(i) = acc.du_adiabatic + acc.du_visc + acc.du_cond;
    } else if (s.form == Formulation::Entropy) {
      // only dissipation changes the entropic function
      rate_out(i) = (s.gamma - 1.0) / math::pow(f.rho(i), s.gamma - 1.0) * acc.du_visc;
    }
    f.vsig(i) = acc.vsig > f.c(i) ? acc.vsig : f.c(i);
  }
};

inline ForceSettings force_settings(const PhysicsOptions& o) {
  return ForceSettings{o.viscosity,
                       o.alpha,
                       o.beta,
                       o.alpha_u,
                       o.has_alpha_field(),
                       o.balsara_active(),
                       o.conduction_active(),
                       o.smoothing == SmoothingMode::Adaptive && o.gradient == Gradient::Kernel,
                       o.gradient == Gradient::IAD,
                       o.formulation,
                       o.gamma};
}

}  // namespace ksph
