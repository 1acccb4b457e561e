#pragma once
// What a scene file holds beyond its initial conditions: dimension, physics,
// end time, output schedule and folder. parse_scene() reads these keys; the
// generator of the scene's kind reads its own [initial] and [box] keys.
#include <cmath>
#include <string>
#include <vector>

#include "physics/kernel_dispatch.hpp"
#include "physics/options.hpp"
#include "physics/presets.hpp"
#include "scene/scene_doc.hpp"

namespace ksph {

struct Scene {
  std::string name, kind, description;
  std::string method_kind;  // whose default method the scene runs (kind_method): its kind's, or for
                            // particles_file the kind its analysis.solution names
  int dim = 1;
  PhysicsOptions physics;
  double t_end = 0;
  std::vector<double> output_times;  // increasing, the last one is t_end
  std::string out_dir;
  int diagnostics_every = 1;
  int progress_seconds = 2;
  int last_good_every = 1;        // steps between checkpoints of the last sound state (0: none kept)
  double last_good_seconds = -1;  // wall seconds between them (< 0: automatic, ~2 % of the run)
};

// eta for the generators' first guess of h (fixed-h runs override h anyway).
inline double initial_eta(const Scene& s) {
  return s.physics.smoothing == SmoothingMode::Adaptive ? s.physics.eta : 1.2;
}

inline const char* formulation_name(Formulation f) {
  return f == Formulation::Energy ? "energy" : (f == Formulation::Entropy ? "entropy" : "isothermal");
}
inline const char* viscosity_name(Viscosity v) {
  return v == Viscosity::None ? "none" : (v == Viscosity::Classic ? "classic" : "signal_velocity");
}

// Every default comes from kind_method (physics/presets.hpp: default_method and
// the kind's own choices), but the choice of individual steps, which the
// scene's kind makes (where they pay).
inline PhysicsOptions read_physics(SceneDoc& doc, int dim, bool individual_by_default = false,
                                   const std::string& kind = "") {
  const PhysicsOptions def = kind_method(kind, 5.0 / 3.0, dim).options;
  PhysicsOptions o = def;
  const std::string form = doc.get_choice("physics.formulation", formulation_name(def.formulation),
                                          {"energy", "entropy", "isothermal"});
  o.formulation = form == "energy" ? Formulation::Energy
                                   : (form == "entropy" ? Formulation::Entropy : Formulation::Isothermal);
  if (o.formulation == Formulation::Isothermal) {
    o.sound_speed = doc.get_double_in("physics.sound_speed", def.sound_speed, 0.0, 1e300);
    o.gamma = 1.0 + 1e-9;  // unused by the isothermal EOS
  } else {
    o.gamma = doc.get_double_in("physics.gamma", def.gamma, 1.0, 1e300);
  }
  o.kernel = *kernel_of_name(doc.get_choice("physics.kernel", kernel_name(def.kernel), kernel_names()));
  const std::string smoothing =
      doc.get_choice("physics.smoothing", def.smoothing == SmoothingMode::Fixed ? "fixed" : "adaptive",
                     {"adaptive", "fixed"});
  if (smoothing == "fixed") {
    o.smoothing = SmoothingMode::Fixed;
    if (!doc.has("physics.h")) doc.require_double("physics.h");  // fixed h needs its value
    o.h_fixed = doc.get_double_in("physics.h", 0.0, 0.0, 1e300);
  } else {
    o.smoothing = SmoothingMode::Adaptive;
    o.eta = doc.get_double_in("physics.eta", o.kernel == def.kernel ? def.eta : default_eta(o.kernel, dim),
                              0.0, 1e300);
    o.h_tolerance = doc.get_double_in("physics.h_tolerance", def.h_tolerance, 0.0, 0.1);
    o.h_max_iterations = static_cast<int>(doc.get_int("physics.h_max_iterations", def.h_max_iterations, 1));
  }
  o.cfl = doc.get_double_in("physics.cfl", def.cfl, 0.0, 1.0 + 1e-12);
  o.accel_factor = doc.get_double_in("physics.accel_factor", def.accel_factor, 0.0, 1e300);
  o.fixed_dt = doc.get_double_in("physics.dt", def.fixed_dt, 0.0, 1e300, true);
  o.individual_steps = doc.get_choice("physics.time_steps", individual_by_default ? "individual" : "global",
                                      {"individual", "global"}) == "individual";
  // the limiter's keys do nothing on global steps (or, the ratio, without the
  // limiter): say so rather than "unknown key"
  const char *limiter_key = "physics.time_step_limiter", *ratio_key = "physics.time_step_limiter_ratio";
  if (!o.individual_steps) {
    for (const char* key : {limiter_key, ratio_key})
      if (doc.has(key)) doc.fail_key(key, "applies only with physics.time_steps = \"individual\"");
  } else {
    o.step_limiter = doc.get_bool(limiter_key, def.step_limiter);
    if (!o.step_limiter && doc.has(ratio_key))
      doc.fail_key(ratio_key, "applies only with physics.time_step_limiter = true");
    if (o.step_limiter) {
      const long ratio = doc.get_int(ratio_key, def.step_ratio);
      if (!PhysicsOptions::step_ratio_allowed(ratio))
        doc.fail_value(ratio_key, "2, 4 or 8 (a power of two)", static_cast<double>(ratio));
      o.step_ratio = static_cast<int>(ratio);
    }
  }
  o.gradient = doc.get_choice("physics.gradient", def.gradient == Gradient::IAD ? "iad" : "kernel",
                              {"kernel", "iad"}) == "iad"
                   ? Gradient::IAD
                   : Gradient::Kernel;

  const std::string visc = doc.get_choice("physics.viscosity.form", viscosity_name(def.viscosity),
                                          {"signal_velocity", "classic", "none"});
  o.viscosity =
      visc == "none" ? Viscosity::None : (visc == "classic" ? Viscosity::Classic : Viscosity::SignalVelocity);
  if (o.viscosity != Viscosity::None) {
    o.beta = doc.get_double_in("physics.viscosity.beta", def.beta, 0.0, 1e300, true);
    o.balsara = doc.get_bool("physics.viscosity.balsara", def.balsara);
    const std::string sw = doc.get_choice(
        "physics.viscosity.switch",
        o.viscosity == Viscosity::Classic ? "none" : switch_name(def.viscosity_switch), switch_names());
    o.viscosity_switch = *switch_of_name(sw);
    // a switch's parameters default to the method's when it is the method's switch, else to its own
    const bool own =
        o.viscosity_switch == def.viscosity_switch || o.viscosity_switch == ViscositySwitch::None;
    o.alpha = doc.get_double_in("physics.viscosity.alpha",
                                own ? def.alpha : switch_defaults(o.viscosity_switch).alpha_initial, 0.0,
                                1e300, true);
    if (o.viscosity_switch != ViscositySwitch::None) {
      const SwitchDefaults sd =
          own ? SwitchDefaults{def.alpha, def.alpha_min, def.alpha_max, def.switch_decay, false}
              : switch_defaults(o.viscosity_switch);
      o.alpha_min = doc.get_double_in("physics.viscosity.alpha_min", sd.alpha_min, 0.0, 1e300, true);
      o.alpha_max = doc.get_double_in("physics.viscosity.alpha_max", sd.alpha_max, 0.0, 1e300, true);
      o.switch_decay = doc.get_double_in("physics.viscosity.decay", sd.decay, 0.0, 1e300);
      if (o.alpha_max < o.alpha_min)
        doc.fail_value("physics.viscosity.alpha_max", "a number >= alpha_min", o.alpha_max);
    }
  } else {
    o.viscosity_switch = ViscositySwitch::None;
  }
  if (o.formulation == Formulation::Energy) {
    o.conductivity = doc.get_bool("physics.conductivity.enabled", def.conductivity);
    if (o.conductivity) {
      o.alpha_u = doc.get_double_in("physics.conductivity.alpha_u", def.alpha_u, 0.0, 1e300, true);
      o.conductivity_switch =
          doc.get_choice("physics.conductivity.switch",
                         def.conductivity_switch == ConductivitySwitch::Sphenix ? "sphenix" : "none",
                         {"none", "sphenix"}) == "sphenix"
              ? ConductivitySwitch::Sphenix
              : ConductivitySwitch::None;
      if (o.conductivity_switch != ConductivitySwitch::None) {
        o.alpha_u_min =
            doc.get_double_in("physics.conductivity.alpha_u_min", def.alpha_u_min, 0.0, o.alpha_u, true);
        o.beta_u = doc.get_double_in("physics.conductivity.beta_u", def.beta_u, 0.0, 1e300, true);
      }
    }
  } else {
    o.conductivity = false;
  }
  return o;
}

// The common keys; the generator reads [initial] and [box].
// individual_by_default(kind): whether the kind runs individual steps unless told.
inline Scene read_scene(SceneDoc& doc, const std::string& default_name,
                        bool (*individual_by_default)(const std::string& kind) = nullptr) {
  Scene s;
  s.kind = doc.get_string("scene.kind", "");
  if (s.kind.empty()) throw SceneError(doc.file() + ": key 'scene.kind' is required (see `ksph scenes`)");
  s.name = doc.get_string("scene.name", default_name);
  s.description = doc.get_string("scene.description", "");
  s.dim = static_cast<int>(doc.get_int("scene.dimension", 1, 1));
  if (s.dim > 3) doc.fail_value("scene.dimension", "1, 2 or 3", s.dim);
  // a file scene that says what problem it holds gets that problem's method
  s.method_kind = s.kind == "particles_file"
                      ? doc.get_choice("analysis.solution", "none", {"none", "shock_tube", "sedov_blast"})
                      : s.kind;
  s.physics =
      read_physics(doc, s.dim, individual_by_default && individual_by_default(s.method_kind), s.method_kind);
  if (!doc.has("time.end")) doc.require_double("time.end");
  s.t_end = doc.get_double_in("time.end", 0.0, 0.0, 1e300);
  if (doc.has("time.output_times")) {
    s.output_times = doc.get_doubles("time.output_times", {});
    for (std::size_t k = 0; k < s.output_times.size(); ++k)
      if (!(s.output_times[k] > 0 && s.output_times[k] <= s.t_end) ||
          (k && s.output_times[k] <= s.output_times[k - 1]))
        doc.fail_value("time.output_times", "increasing times in (0, time.end]", s.output_times[k]);
    if (s.output_times.empty() || s.output_times.back() < s.t_end) s.output_times.push_back(s.t_end);
  } else {
    const long n = doc.get_int("time.snapshots", 10, 1);
    for (long k = 1; k <= n; ++k) s.output_times.push_back(s.t_end * static_cast<double>(k) / n);
  }
  s.out_dir = doc.get_string("output.dir", "runs/" + s.name);
  s.diagnostics_every = static_cast<int>(doc.get_int("output.diagnostics_every", 1, 1));
  s.progress_seconds = static_cast<int>(doc.get_int("output.progress_seconds", 2, 0));
  s.last_good_every = static_cast<int>(doc.get_int("output.last_good_every", 1, 0));
  if (doc.has("output.last_good_seconds"))
    s.last_good_seconds = doc.get_double_in("output.last_good_seconds", 0.0, 0.0, 1e300, true);
  return s;
}

}  // namespace ksph
