#pragma once
// `ksph run` and `ksph check`: scene file -> validated Scene -> initial
// conditions -> step loop with snapshots, diagnostics, progress and summary.
// Nothing is written until the scene, its physics and the output folder check out.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/snapshot.hpp"
#include "scene/registry.hpp"

namespace ksph {

// The run went bad (a particle's state is not physical): exit status 1. On
// several ranks every rank throws it (they found it together); rank 0 reports it.
struct RunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunRequest {
  std::string scene_path;  // empty: the built-in default scene
  std::string scene_text;  // used when scene_path is empty
  std::vector<std::string> sets;
  std::string out_dir;
  std::string restart;
  std::string write_initial;  // write the initial conditions to this file and stop
  bool check_only = false;
};

inline std::vector<std::string> active_terms(const PhysicsOptions& o) {
  std::vector<std::string> t;
  t.push_back(o.smoothing == SmoothingMode::Adaptive ? "density:adaptive_h" : "density:fixed_h");
  if (o.smoothing == SmoothingMode::Adaptive && o.gradient == Gradient::Kernel) t.push_back("grad_h");
  t.push_back(o.formulation == Formulation::Energy
                  ? "eos:ideal_gas(energy)"
                  : (o.formulation == Formulation::Entropy ? "eos:ideal_gas(entropy)" : "eos:isothermal"));
  t.push_back(std::string("kernel:") + kernel_name(o.kernel));
  if (o.viscosity == Viscosity::SignalVelocity) t.push_back("viscosity:signal_velocity");
  if (o.viscosity == Viscosity::Classic) t.push_back("viscosity:classic");
  if (o.has_alpha_field()) t.push_back(std::string("switch:") + switch_name(o.viscosity_switch));
  if (o.balsara_active()) t.push_back("switch:balsara");
  if (o.conduction_active())
    t.push_back(o.conductivity_switch_active() ? "conductivity:sphenix" : "conductivity:price2008");
  if (o.gradient == Gradient::IAD) t.push_back("gradient:iad");
  t.push_back(o.fixed_dt > 0 ? "dt:fixed" : "dt:cfl");
  if (o.individual_steps_active()) t.push_back(o.step_limiter ? "dt:individual+limiter" : "dt:individual");
  return t;
}

inline std::string snapshot_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snapshot_%04d.h5", index);
  return buf;
}

inline int snapshot_index(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  int k = -1;
  if (std::sscanf(name.c_str(), "snapshot_%d.h5", &k) != 1 || k < 0)
    throw std::runtime_error(path + ": a restart file is a snapshot_NNNN.h5 written by ksph");
  return k;
}

// Defined in app/run_dimension.hpp, instantiated in src/app/run_<d>d.cpp.
template <int Dim>
int run_dimension(SceneDoc& doc, Scene& scene, const SceneKind& kind, const RunRequest& req);
extern template int run_dimension<1>(SceneDoc&, Scene&, const SceneKind&, const RunRequest&);
extern template int run_dimension<2>(SceneDoc&, Scene&, const SceneKind&, const RunRequest&);
extern template int run_dimension<3>(SceneDoc&, Scene&, const SceneKind&, const RunRequest&);

inline int run_scene(const RunRequest& req) {
  std::vector<std::string> sets = req.sets;
  SceneDoc doc;
  if (!req.restart.empty()) {
    if (!std::filesystem::exists(req.restart)) throw SceneError(req.restart + ": no such restart file");
    auto [text, saved_sets] = snapshot_scene(req.restart);
    doc = SceneDoc::from_string(text, req.restart + " (scene)");
    sets.insert(sets.begin(), saved_sets.begin(), saved_sets.end());
  } else if (req.scene_path.empty()) {
    doc = SceneDoc::from_string(req.scene_text, "(built-in default scene)");
  } else {
    doc = SceneDoc::from_file(req.scene_path);
  }
  for (const auto& s : sets) doc.set(s);
  const std::string stem =
      req.scene_path.empty() ? "default" : std::filesystem::path(req.scene_path).stem().string();
  Scene scene = read_scene(doc, stem, kind_runs_individual_steps);
  const SceneKind& kind = find_scene_kind(doc, scene.kind);
  switch (scene.dim) {
    case 1:
      return run_dimension<1>(doc, scene, kind, req);
    case 2:
      return run_dimension<2>(doc, scene, kind, req);
    default:
      return run_dimension<3>(doc, scene, kind, req);
  }
}

}  // namespace ksph
