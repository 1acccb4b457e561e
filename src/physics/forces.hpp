#pragma once
// Accelerations and thermal rates: the grad-h pressure force (Price 2012,
// eq. 93), artificial viscosity in the signal-velocity form (Monaghan 1997, as
// Phantom writes it: q = -rho alpha v_sig (v_ij . r_hat) / 2 for approaching
// pairs) or the classic Monaghan & Gingold (1983) Pi_ij of the seed report,
// the Balsara (1995) shear limiter, and artificial conductivity on u (Price
// 2008) with each particle's coefficient (constant, or a conductivity switch's:
// the pair takes the pressure-weighted mean, as SPHENIX does). Every pair term
// is antisymmetric, so momentum is conserved to round-off. With the SPHENIX
// switch the same pairs also give what the switch reads (the Laplacian of u
// and the neighbours' largest alpha; physics/conductivity_switch.hpp), so the
// switch needs no neighbour pass of its own.
//
// Two stages: prepare_forces() computes each particle's factors once (1/h,
// P/(Omega rho^2), 1/(Omega rho), alpha times the Balsara factor, 1/Omega,
// alpha_u P, m/rho);
// ForceEval's pair() then reads them for i and j. The viscosity form, the
// conductivity and the gradient (kernel or IAD) are template parameters
// (physics/force_scheme.hpp picks them from the run's options).
#include "physics/density.hpp"
#include "physics/eos.hpp"
#include "physics/iad.hpp"

namespace ksph {

struct SignalVelocityViscosity {};  // Monaghan (1997); also "no viscosity" with alpha = beta = 0
struct ClassicViscosity {};         // Monaghan & Gingold (1983)

struct ForceSettings {
  Real beta, gamma;
  Formulation form;
  Real adiabatic;  // 1: the thermal rate is du/dt (all heating), 0: the entropy's (dissipation only)
};

// Per-particle factors, computed once per step before the pair loop.
template <int Dim, class Space>
struct ForceFactors {
  ScalarView<Space> inv_h, pre, g, alpha, inv_omega, au;  // inv_omega, au: conductivity only
  ScalarView<Space> vol;                                  // m / rho: the conductivity switch only

  void allocate(std::size_t n, bool conduction, bool conductivity_switch) {
    if (conductivity_switch && vol.extent(0) < padded(n))
      vol = ScalarView<Space>("ksph::force::vol", padded(n));
    if (inv_h.extent(0) >= padded(n)) return;
    inv_h = ScalarView<Space>("ksph::force::inv_h", padded(n));
    pre = ScalarView<Space>("ksph::force::pre", padded(n));
    g = ScalarView<Space>("ksph::force::g", padded(n));
    alpha = ScalarView<Space>("ksph::force::alpha", padded(n));
    if (conduction) {
      inv_omega = ScalarView<Space>("ksph::force::inv_omega", padded(n));
      au = ScalarView<Space>("ksph::force::au", padded(n));
    }
  }
  std::size_t bytes_per_particle() const {
    return sizeof(Real) * (4 + (inv_omega.extent(0) > 0 ? 2 : 0) + (vol.extent(0) > 0 ? 1 : 0));
  }
};

template <int Dim, class Space>
void prepare_forces(const ParticleSet<Dim, Space>& ps, const PhysicsOptions& o,
                    ForceFactors<Dim, Space>& ff) {
  // to the particles' capacity: reallocated only when their Views are, not at every ghost count
  ff.allocate(ps.capacity(), o.conduction_active(), o.conductivity_switch_active());
  const auto f = FluidViews<Dim, Space>::from(ps);
  const auto F = ff;
  const bool grad_h = o.smoothing == SmoothingMode::Adaptive && o.gradient == Gradient::Kernel;
  const bool visc = o.viscosity != Viscosity::None, field = o.has_alpha_field(), balsara = o.balsara_active();
  const bool cond = o.conduction_active(), cond_switch = o.conductivity_switch_active();
  const Real alpha0 = static_cast<Real>(o.alpha), alpha_u = static_cast<Real>(o.alpha_u);
  const auto alpha_d = cond_switch ? ps.scalar(Scalar::DiffusionAlpha) : ScalarView<Space>();
  Kokkos::parallel_for(
      "ksph::force::prepare", Kokkos::RangePolicy<Space>(0, ps.size()), KOKKOS_LAMBDA(int i) {
        const Real rho = f.rho(i), h = f.h(i);
        const Real omega = grad_h ? f.omega(i) : Real(1);
        F.inv_h(i) = Real(1) / h;
        F.pre(i) = f.P(i) / (omega * rho * rho);
        F.g(i) = Real(1) / (omega * rho);
        Real a = visc ? (field ? f.alpha(i) : alpha0) : Real(0);
        if (balsara) {
          const Real dv = math::fabs(f.divv(i));
          a *= dv / (dv + f.curlv(i) + Real(1e-4) * f.c(i) / h);
        }
        F.alpha(i) = a;
        if (cond) {
          F.inv_omega(i) = Real(1) / omega;
          F.au(i) = (cond_switch ? alpha_d(i) : alpha_u) * f.P(i);
        }
        if (cond_switch) F.vol(i) = f.m(i) / rho;
      });
}

// CondSwitch (with Cond): the pairs also sum the SPHENIX switch's Laplacian of
// u and find the neighbours' largest viscosity alpha (the j within i's support).
template <int Dim, class Space, class K, class Visc, bool Cond, bool IAD, bool CondSwitch = false>
struct ForceEval {
  static_assert(Cond || !CondSwitch, "the conductivity switch needs the conduction");
  static constexpr bool classic = std::is_same<Visc, ClassicViscosity>::value;
  // j values, in this order (present ones only)
  static constexpr int jM = 0, jIH = 1, jV = 2, jRho = jV + Dim, jC = jRho + 1, jPre = jC + 1, jG = jPre + 1,
                       jA = jG + 1, jH = jA + 1;
  static constexpr int jU = jH + (classic ? 1 : 0), jP = jU + 1, jIOm = jP + 1, jAu = jIOm + 1;
  static constexpr int jVol = jU + (Cond ? 4 : 0), jAv = jVol + 1;  // m/rho, the switch's alpha
  static constexpr int jMat = jVol + (CondSwitch ? 2 : 0), jOk = jMat + Dim * Dim;
  static constexpr int n_j = jMat + (IAD ? Dim * Dim + 1 : 0);
  enum Sum { Du = Dim, LapU = Dim + 1 };  // a_i (Dim), the thermal rate's sum, the Laplacian of u
  static constexpr int n_sum = Dim + 1 + (CondSwitch ? 1 : 0);
  enum Max { Vsig, AlphaNgb };  // signal velocity, the neighbours' largest alpha
  static constexpr int n_max = CondSwitch ? 2 : 1;
  static constexpr bool symmetric = true;  // pair_sym(): each pair once (HalfShell)
  struct I {
    Real m, h, inv_h, v[Dim], rho, c, pre, g, alpha, u, P, inv_omega, au, ok, vol, av;
    Real C[IAD ? Dim * Dim : 1];
  };

  FluidViews<Dim, Space> f;
  ForceFactors<Dim, Space> ff;
  IadMatrices<Dim, Space> iad;
  ScalarView<Space> search;  // each particle's search radius (neighbors/far_reach.hpp)
  ForceSettings s;
  VectorView<Dim, Space> a_out;
  ScalarView<Space> rate_out;
  // CondSwitch: the viscosity alpha the switch caps by (the field, or the constant's
  // factors when there is none: the cap is off then) and its outputs
  ScalarView<Space> switch_alpha, lap_out, alpha_ngb_out;

  KOKKOS_INLINE_FUNCTION I load_i(int i) const {
    I iv{};
    iv.m = f.m(i);
    iv.h = f.h(i);
    iv.inv_h = ff.inv_h(i);
    for (int d = 0; d < Dim; ++d) iv.v[d] = f.v(i, d);
    iv.rho = f.rho(i), iv.c = f.c(i), iv.pre = ff.pre(i), iv.g = ff.g(i), iv.alpha = ff.alpha(i);
    if constexpr (Cond) iv.u = f.u(i), iv.P = f.P(i), iv.inv_omega = ff.inv_omega(i), iv.au = ff.au(i);
    if constexpr (CondSwitch) iv.vol = ff.vol(i), iv.av = switch_alpha(i);
    if constexpr (IAD) {
      iv.ok = iad.ok(i);
      for (int k = 0; k < Dim * Dim; ++k) iv.C[k] = iad.C(i, k);
    }
    return iv;
  }
  // Pairs count while r < max(H_i, H_j): out to the largest support that reaches i.
  KOKKOS_INLINE_FUNCTION double radius(int i, const I&) const { return static_cast<double>(search(i)); }
  const Real* j_field(int k) const {
    if (k == jM) return f.m.data();
    if (k == jIH) return ff.inv_h.data();
    if (k >= jV && k < jV + Dim) return f.v.data() + (k - jV) * f.v.stride(1);
    if (k == jRho) return f.rho.data();
    if (k == jC) return f.c.data();
    if (k == jPre) return ff.pre.data();
    if (k == jG) return ff.g.data();
    if (k == jA) return ff.alpha.data();
    if (classic && k == jH) return f.h.data();
    if (Cond && k == jU) return f.u.data();
    if (Cond && k == jP) return f.P.data();
    if (Cond && k == jIOm) return ff.inv_omega.data();
    if (Cond && k == jAu) return ff.au.data();
    if (CondSwitch && k == jVol) return ff.vol.data();
    if (CondSwitch && k == jAv) return switch_alpha.data();
    if (IAD && k >= jMat && k < jOk) return iad.C.data() + (k - jMat) * iad.C.stride(1);
    return iad.ok.data();
  }

  // Where the half shell may accumulate the sums before finish(): the outputs
  // themselves (finish() then rewrites them in place), so no scratch is needed.
  Real* sum_target(int k) const {
    if (k < Dim) return a_out.data() + k * a_out.stride(1);
    if (k == LapU) return lap_out.data();
    return rate_out.extent(0) ? rate_out.data() : nullptr;
  }
  Real* max_target(int k) const { return k == Vsig ? f.vsig.data() : alpha_ngb_out.data(); }

  // grad_k W_ij for the kernel of particle k: the kernel gradient F dx / r, or
  // IAD's -W C_k dx where C_k is invertible (a mirror ghost's matrix is its
  // source's, reflected: entry (a, b) flips sign when one of a, b is mirrored).
  KOKKOS_FORCEINLINE_FUNCTION static void gradient(const Real (&dx)[Dim], Real F_over_r, Real W,
                                                   const Real* C, Real ok, int mirror, Real (&g)[Dim]) {
    for (int a = 0; a < Dim; ++a) {
      g[a] = F_over_r * dx[a];
      if constexpr (IAD) {
        Real sum = 0;
        for (int b = 0; b < Dim; ++b)
          sum += mirror_sign(mirror, a) * mirror_sign(mirror, b) * C[a * Dim + b] * dx[b];
        g[a] = ok > Real(0) ? -W * sum : g[a];
      }
    }
  }

  // i's side of the pair, and with Sym j's side too (both from one evaluation:
  // the reaction is -m_i/m_j of i's momentum term, the heating uses j's factors).
  template <bool Sym>
  KOKKOS_FORCEINLINE_FUNCTION void evaluate(const I& iv, const Real (&jv)[n_j], const Real (&dx)[Dim],
                                            Real r2, int mirror, Real (&sum)[n_sum], Real (&mx)[n_max],
                                            Real (&sum_j)[n_sum], Real (&mx_j)[n_max]) const {
    const Real r = math::sqrt(r2);
    const Real inv_r = r2 > Real(0) ? Real(1) / r : Real(0);
    const Real ihj = jv[jIH];
    const Real qi = r * iv.inv_h, qj = r * ihj;
    const Real Gi = K::dw_over_r(qi, iv.inv_h), Gj = K::dw_over_r(qj, ihj);  // (1/r) dW/dr
    Real gi[Dim], gj[Dim];
    Real Wi = 0, Wj = 0;
    if constexpr (IAD) Wi = K::w(qi, iv.inv_h), Wj = K::w(qj, ihj);
    Real Cj[IAD ? Dim * Dim : 1];
    for (int k = 0; k < (IAD ? Dim * Dim : 0); ++k) Cj[k] = jv[jMat + k];
    gradient(dx, Gi, Wi, iv.C, iv.ok, 0, gi);
    gradient(dx, Gj, Wj, Cj, IAD ? jv[IAD ? jOk : 0] : Real(0), mirror, gj);

    Real vdotdx = 0, vgi = 0, vgj = 0;
    for (int d = 0; d < Dim; ++d) {
      const Real vij = iv.v[d] - mirror_sign(mirror, d) * jv[jV + d];
      vdotdx += vij * dx[d];
      vgi += vij * gi[d];
      vgj += vij * gj[d];
    }
    const Real vr = vdotdx * inv_r;              // v_ij . r_hat
    const Real w = vr < Real(0) ? vr : Real(0);  // approaching pairs only
    const Real mj = jv[jM], rhoj = jv[jRho], cj = jv[jC];
    Real coef_i = iv.pre, coef_j = jv[jPre];  // a_i -= m_j (coef_i g_i + coef_j g_j)
    Real heat_i, heat_j;                      // viscous heating per unit partner mass
    Real extra[Dim];                          // the classic Pi term, (gi + gj) Pi / 2
    if constexpr (!classic) {
      const Real qterm_i = Real(-0.5) * (iv.alpha * iv.c - s.beta * w) * w * iv.g;
      const Real qterm_j = Real(-0.5) * (jv[jA] * cj - s.beta * w) * w * jv[jG];
      coef_i += qterm_i, coef_j += qterm_j;
      heat_i = qterm_i * vgi, heat_j = qterm_j * vgj;
      for (int d = 0; d < Dim; ++d) extra[d] = Real(0);
    } else {
      const Real hbar = Real(0.5) * (iv.h + jv[jH]);
      const Real mu = hbar * w * r / (r2 + Real(0.01) * hbar * hbar);
      const Real Pi = (Real(-0.25) * (iv.alpha + jv[jA]) * (iv.c + cj) * mu + s.beta * mu * mu) /
                      (Real(0.5) * (iv.rho + rhoj));
      heat_i = heat_j = Real(0.25) * Pi * (vgi + vgj);
      for (int d = 0; d < Dim; ++d) extra[d] = Real(0.5) * Pi * (gi[d] + gj[d]);
    }
    for (int d = 0; d < Dim; ++d) {
      const Real force = coef_i * gi[d] + coef_j * gj[d] + extra[d];
      sum[d] = -mj * force;
      if constexpr (Sym) sum_j[d] = iv.m * force;
    }
    Real du_i = heat_i, du_j = heat_j;
    // adiabatic heating: a factor, not a branch (a branch on a constant stops g++ vectorising)
    du_i += s.adiabatic * iv.pre * vgi, du_j += s.adiabatic * jv[jPre] * vgj;
    if constexpr (Cond) {
      // alpha_u of the pair: (alpha_i P_i + alpha_j P_j) / (P_i + P_j); one division per pair
      const Real Psum = iv.P + jv[jP], rhosum = iv.rho + rhoj;
      const Real d = Real(1) / (rhosum * Psum + Real(1e-30));
      const Real inv_rhobar = Real(2) * Psum * d, alpha_u = (iv.au + jv[jAu]) * rhosum * d;
      const Real vsig_u = math::sqrt(math::fabs(iv.P - jv[jP]) * inv_rhobar);
      const Real cond = alpha_u * vsig_u * (iv.u - jv[jU]) * inv_rhobar * Real(0.5) * r *
                        (Gi * iv.inv_omega + Gj * jv[jIOm]);
      du_i += cond, du_j -= cond;
    }
    if constexpr (CondSwitch) {  // lap(u)_i = 2 sum_j m_j / rho_j (u_i - u_j) (1/r) dW(h_i)/dr
      const Real du = iv.u - jv[jU];
      sum[LapU] = jv[jVol] * du * Gi;
      if constexpr (Sym) sum_j[LapU] = -iv.vol * du * Gj;
      mx[AlphaNgb] = qi < Real(K::radius) ? jv[jAv] : Kokkos::reduction_identity<Real>::max();
      if constexpr (Sym)
        mx_j[AlphaNgb] = qj < Real(K::radius) ? iv.av : Kokkos::reduction_identity<Real>::max();
    }
    sum[Du] = mj * du_i;
    if constexpr (Sym) sum_j[Du] = iv.m * du_j;
    const bool neighbour = r2 > Real(0) && (qi < Real(K::radius) || qj < Real(K::radius));
    mx[Vsig] = neighbour ? iv.c + cj - Real(2) * w : Kokkos::reduction_identity<Real>::max();
    if constexpr (Sym) mx_j[Vsig] = mx[Vsig];
  }

  KOKKOS_FORCEINLINE_FUNCTION void pair(const I& iv, const Real (&jv)[n_j], const Real (&dx)[Dim], Real r2,
                                        int mirror, Real (&sum)[n_sum], Real (&mx)[n_max]) const {
    evaluate<false>(iv, jv, dx, r2, mirror, sum, mx, sum, mx);
  }
  KOKKOS_FORCEINLINE_FUNCTION void pair_sym(const I& iv, const Real (&jv)[n_j], const Real (&dx)[Dim],
                                            Real r2, int mirror, Real (&sum)[n_sum], Real (&mx)[n_max],
                                            Real (&sum_j)[n_sum], Real (&mx_j)[n_max]) const {
    evaluate<true>(iv, jv, dx, r2, mirror, sum, mx, sum_j, mx_j);
  }

  KOKKOS_INLINE_FUNCTION void finish(int i, const I& iv, const SumsOf<ForceEval>& acc) const {
    for (int d = 0; d < Dim; ++d) a_out(i, d) = acc.sum[d];
    if (s.form == Formulation::Energy) {
      rate_out(i) = acc.sum[Du];
    } else if (s.form == Formulation::Entropy) {
      // only dissipation changes the entropic function
      rate_out(i) = (s.gamma - Real(1)) / math::pow(iv.rho, s.gamma - Real(1)) * acc.sum[Du];
    }
    f.vsig(i) = acc.max[Vsig] > iv.c ? acc.max[Vsig] : iv.c;
    if constexpr (CondSwitch) {  // i itself counts among its neighbours (the half shell skips the self pair)
      lap_out(i) = Real(2) * acc.sum[LapU];
      alpha_ngb_out(i) = acc.max[AlphaNgb] > iv.av ? acc.max[AlphaNgb] : iv.av;
    }
  }
};

inline ForceSettings force_settings(const PhysicsOptions& o) {
  return ForceSettings{static_cast<Real>(o.viscosity == Viscosity::None ? 0.0 : o.beta),
                       static_cast<Real>(o.gamma), o.formulation,
                       o.formulation == Formulation::Energy ? Real(1) : Real(0)};
}

}  // namespace ksph
