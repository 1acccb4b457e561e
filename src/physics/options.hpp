#pragma once
// The physics a run asks for. Everything a scene does not switch on costs
// neither memory nor time (see required_fields()).
#include <stdexcept>
#include <string>

#include "core/fields.hpp"
#include "physics/kernels.hpp"
#include "physics/switches/registry.hpp"

namespace ksph {

enum class SmoothingMode { Fixed, Adaptive };
enum class Formulation { Energy, Entropy, Isothermal };
enum class Viscosity { None, SignalVelocity, Classic };  // Monaghan 1997 / Monaghan & Gingold 1983
enum class Gradient { Kernel, IAD };
// Conductivity coefficient: constant alpha_u (Price 2008), or per particle,
// raised by the Laplacian of u and switched off in viscous flow (SPHENIX,
// Borrow et al. 2022; physics/conductivity_switch.hpp).
enum class ConductivitySwitch { None, Sphenix };

struct PhysicsOptions {
  KernelType kernel = KernelType::WendlandC4;
  SmoothingMode smoothing = SmoothingMode::Adaptive;
  double h_fixed = 0.0;  // Fixed: the smoothing length of every particle
  double eta = 1.5;      // Adaptive: h = eta (m / rho)^(1/d)
  double h_tolerance = 1e-4;
  int h_max_iterations = 30;

  Formulation formulation = Formulation::Energy;
  double gamma = 5.0 / 3.0;
  double sound_speed = 1.0;  // Isothermal only

  Viscosity viscosity = Viscosity::SignalVelocity;
  double alpha = 1.0;  // constant alpha, or the initial alpha of a switch
  double beta = 2.0;   // signal-velocity beta (SignalVelocity), mu^2 coefficient (Classic)
  ViscositySwitch viscosity_switch = ViscositySwitch::MorrisMonaghan;
  double alpha_min = MorrisMonaghanSwitch::alpha_min, alpha_max = MorrisMonaghanSwitch::alpha_max;
  double switch_decay = MorrisMonaghanSwitch::decay;  // what decay means: the switch's header
  bool balsara = false;

  bool conductivity = true;  // Price (2008), on u; Energy formulation only
  double alpha_u = 1.0;      // constant coefficient, or the switch's maximum
  ConductivitySwitch conductivity_switch = ConductivitySwitch::None;
  double alpha_u_min = 0.0, beta_u = 1.0;  // the switch's floor and growth factor

  Gradient gradient = Gradient::Kernel;

  double cfl = 0.3;            // dt <= cfl h / v_sig
  double accel_factor = 0.25;  // dt <= f sqrt(h / |a|)
  double fixed_dt = 0.0;       // > 0: the seed's fixed step
  // Individual (power-of-two block) steps instead of one global step; the
  // limiter wakes a particle whose neighbour's step is more than step_ratio
  // (2, 4 or 8) times shorter. A pair's two halves are kicked over steps up to
  // that ratio apart, which is where individual steps lose energy: Sedov 3D
  // 32^3 drifts 1.3e-3 at 4, 2.5e-4 at 2 (for 1.5x the particle updates).
  bool individual_steps = false;
  bool step_limiter = true;
  int step_ratio = 4;
  static bool step_ratio_allowed(long r) { return r == 2 || r == 4 || r == 8; }
  // The bins a neighbour may lie above a due particle's (0: no limiter).
  int limiter_gap() const {
    if (!step_limiter) return 0;
    int gap = 0;
    while ((2 << gap) <= step_ratio) ++gap;
    return gap;
  }

  // Individual steps need a step of their own per particle (not the seed's fixed
  // dt) and adaptive h (an inactive particle's h and rho are predicted together).
  bool individual_steps_active() const {
    return individual_steps && fixed_dt == 0.0 && smoothing == SmoothingMode::Adaptive;
  }

  bool has_alpha_field() const {
    return viscosity != Viscosity::None && viscosity_switch != ViscositySwitch::None;
  }
  // the switch keeps d alpha / dt for the drift
  bool has_alpha_rate() const { return has_alpha_field() && switch_defaults(viscosity_switch).has_rate; }
  bool balsara_active() const { return viscosity != Viscosity::None && balsara; }
  // div v also predicts an inactive particle's h and rho under individual steps.
  bool needs_velocity_divergence() const {
    return has_alpha_field() || balsara_active() || individual_steps_active();
  }
  bool conduction_active() const { return conductivity && formulation == Formulation::Energy; }
  bool conductivity_switch_active() const {
    return conduction_active() && conductivity_switch != ConductivitySwitch::None;
  }

  // Throws std::invalid_argument with the offending option.
  void validate() const {
    auto fail = [](const std::string& what) { throw std::invalid_argument("physics: " + what); };
    if (formulation != Formulation::Isothermal && !(gamma > 1.0)) fail("gamma must be > 1");
    if (formulation == Formulation::Isothermal && !(sound_speed > 0.0)) fail("sound_speed must be > 0");
    if (smoothing == SmoothingMode::Fixed && !(h_fixed > 0.0)) fail("fixed smoothing length must be > 0");
    if (smoothing == SmoothingMode::Adaptive && !(eta > 0.0)) fail("eta must be > 0");
    if (!(h_tolerance > 0.0) || h_max_iterations < 1) fail("h tolerance must be > 0 and iterations >= 1");
    if (alpha < 0.0 || beta < 0.0) fail("alpha and beta must be >= 0");
    if (viscosity_switch != ViscositySwitch::None && !(alpha_min >= 0.0 && alpha_max >= alpha_min))
      fail("need 0 <= alpha_min <= alpha_max");
    if (!(cfl > 0.0 && cfl <= 1.0)) fail("cfl must be in (0, 1]");
    if (!(accel_factor > 0.0)) fail("accel_factor must be > 0");
    if (fixed_dt < 0.0) fail("fixed dt must be >= 0");
    if (!step_ratio_allowed(step_ratio)) fail("the step limiter's ratio must be 2, 4 or 8");
    if (alpha_u < 0.0) fail("alpha_u must be >= 0");
    if (alpha_u_min < 0.0 || alpha_u_min > alpha_u || beta_u < 0.0)
      fail("need 0 <= alpha_u_min <= alpha_u and beta_u >= 0");
  }

  // The per-particle attributes this physics reads or writes.
  FieldSet required_fields() const {
    FieldSet f;
    f.add(Vector::Acceleration)
        .add(Scalar::Density)
        .add(Scalar::SmoothingLength)
        .add(Scalar::Pressure)
        .add(Scalar::SoundSpeed)
        .add(Scalar::SignalSpeed)
        .add(Scalar::NeighborCount);
    if (smoothing == SmoothingMode::Adaptive) f.add(Scalar::Omega);
    if (formulation == Formulation::Energy) f.add(Scalar::InternalEnergy).add(Scalar::ThermalRate);
    if (formulation == Formulation::Entropy) f.add(Scalar::Entropy).add(Scalar::ThermalRate);
    if (needs_velocity_divergence()) f.add(Scalar::DivV);
    if (balsara_active()) f.add(Scalar::CurlV);
    if (has_alpha_field()) f.add(Scalar::ViscosityAlpha);
    if (has_alpha_rate()) f.add(Scalar::AlphaRate);
    if (individual_steps_active()) f.add(Scalar::TimeBin).add(Scalar::TimeStep);
    if (conductivity_switch_active()) f.add(Scalar::DiffusionAlpha);
    return f;
  }
};

}  // namespace ksph
