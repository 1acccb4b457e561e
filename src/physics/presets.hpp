#pragma once
// Named method presets.
#include <string>
#include <vector>

#include "physics/options.hpp"

namespace ksph {

// The seed report's method: cubic spline, one fixed h for every particle,
// density-entropy formulation, Monaghan & Gingold (1983) viscosity with
// alpha = 1, beta = 2, no switches, no conductivity. dt > 0 fixes the step.
inline PhysicsOptions seed_method(double h, double gamma, double dt = 0.0) {
  PhysicsOptions o;
  o.kernel = KernelType::Cubic;
  o.smoothing = SmoothingMode::Fixed;
  o.h_fixed = h;
  o.formulation = Formulation::Entropy;
  o.gamma = gamma;
  o.viscosity = Viscosity::Classic;
  o.alpha = 1.0;
  o.beta = 2.0;
  o.viscosity_switch = ViscositySwitch::None;
  o.conductivity = false;
  o.fixed_dt = dt;
  return o;
}

// eta (h = eta (m/rho)^(1/d)) that suits each kernel: about the same
// neighbour number whatever the kernel (cubic 1.2, quintic 1.0, Wendland 1.5 in 2D/3D).
inline double default_eta(KernelType k, int dim) {
  switch (k) {
    case KernelType::Cubic:
      return dim == 1 ? 1.0 : 1.2;
    case KernelType::Quintic:
      return 1.0;
    default:
      return 1.5;
  }
}

// ksph's default, the one source of every default a scene file does not set
// (scene/scene.hpp reads its keys with these values): adaptive h with grad-h
// terms, density-energy formulation, signal-velocity viscosity with a Morris &
// Monaghan switch, Price (2008) conductivity on u. Per dimension, chosen by the
// error-against-run-time fronts (perf/README.md, "The default method"):
//  1D: the cubic spline at eta = 1 (a B-spline with h equal to the spacing sums
//      to exactly one on a lattice) and CFL 0.6 (2 % more Sod error for half
//      the steps);
//  2D: Wendland C4 at eta = 1.5 with IAD gradients (Garcia-Senz et al. 2012:
//      the McNally Kelvin-Helmholtz mode grows; Gresho, Sod, Noh errors fall);
//  3D: Wendland C4 at eta = 1.5 (a lattice at rest stays at rest: with the
//      cubic spline at 50 neighbours its noise grows to 3e-7 c in 2e4 steps,
//      and planar shocks on a lattice are 1.3x worse).
// CFL 0.3 in 2D/3D. A scene kind may take another method where its problem
// is better served (kind_method below).
inline PhysicsOptions default_method(double gamma, int dim) {
  PhysicsOptions o;
  o.gamma = gamma;
  if (dim == 1) o.kernel = KernelType::Cubic;
  if (dim == 1) o.cfl = 0.6;
  o.eta = default_eta(o.kernel, dim);
  if (dim == 2) o.gradient = Gradient::IAD;
  return o;
}

// The default method of a scene kind: default_method changed where the kind's
// problem is better served, the scene keys that spell the change (what
// `ksph check` prints), and why (empty: no change). Measured in
// perf/README.md, "The default method".
struct KindMethod {
  PhysicsOptions options;
  std::vector<std::string> keys;
  std::string why;
};
inline KindMethod kind_method(const std::string& kind, double gamma, int dim) {
  KindMethod m{default_method(gamma, dim), {}, ""};
  if (kind == "shock_tube") {
    m.options.conductivity = false;
    m.keys = {"physics.conductivity.enabled = false"};
    m.why =
        "no conductivity in shock tubes: it smears the contact (Sod's L1 of rho 1.3-1.5x at equal wall "
        "time); physics.conductivity.enabled = true removes the contact's pressure blip instead";
  } else if (kind == "kelvin_helmholtz" && dim == 2) {
    m.options.conductivity_switch = ConductivitySwitch::Sphenix;
    m.keys = {"physics.conductivity.switch = \"sphenix\""};
    m.why =
        "the SPHENIX conductivity switch in shear layers: the mode grows faster at a given resolution "
        "(64^2: M(1.5) 0.037 against 0.031; the converged growth is larger still, >= 0.13)";
  } else if (kind == "sedov_blast" && dim == 3) {
    m.options.kernel = KernelType::Cubic;
    m.options.eta = 1.1272;
    m.options.conductivity_switch = ConductivitySwitch::Sphenix;
    m.options.cfl = 0.4;
    m.options.step_ratio = 2;
    m.options.h_tolerance = 1e-3;
    m.keys = {"physics.kernel = \"cubic\"",
              "physics.eta = 1.1272",
              "physics.conductivity.switch = \"sphenix\"",
              "physics.cfl = 0.4",
              "physics.time_step_limiter_ratio = 2",
              "physics.h_tolerance = 1e-3"};
    m.why =
        "the cubic spline at SWIFT's 48 neighbours with the SPHENIX conductivity switch in blasts (at equal "
        "wall time 0.77-0.85x the Sedov error of Wendland C4 at 113 neighbours), with CFL 0.4 and "
        "neighbours' steps within 2x: the error and wall time of CFL 0.3 within 4x, with 1.1-9x less "
        "energy drift; h solved to 1e-3 (1.76 density passes per step instead of 1.94: 0.945x the wall at "
        "48^3 and 64^3, the same L1 to 0.2 %)";
  }
  return m;
}

}  // namespace ksph
