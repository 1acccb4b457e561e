#pragma once
// The scene kinds: name, one-line summary, and per dimension the generator of
// initial conditions and the analysis against the exact or analytic solution.
#include <map>
#include <string>
#include <vector>

#include "scene/generators/blasts.hpp"
#include "scene/generators/gresho.hpp"
#include "scene/generators/kelvin_helmholtz.hpp"
#include "scene/generators/particles_file.hpp"
#include "scene/generators/shock_tube_scene.hpp"
#include "scene/generators/uniform_scenes.hpp"

namespace ksph {

template <int Dim>
using Generator = InitialConditions<Dim> (*)(SceneDoc&, const Scene&);
template <int Dim>
using Analysis = AnalysisResult (*)(SceneDoc&, const Scene&, const HostState<Dim>&);
// A kind that reads its particles rather than generating them (the box only, from
// the named file's header, on a restart).
template <int Dim>
using Loader = LoadedParticles<Dim> (*)(SceneDoc&, const Scene&, const std::string&);

struct SceneKind {
  const char* name;
  const char* summary;
  Generator<1> gen1;
  Generator<2> gen2;
  Generator<3> gen3;
  Analysis<1> ana1;
  Analysis<2> ana2;
  Analysis<3> ana3;
  // Individual time steps by default: the flow spans sound speeds far apart
  // (a hot blast in cold gas, a hot plateau in cold infall), so most particles
  // may take steps many times the shortest one.
  bool individual_steps = false;
  Loader<1> load1 = nullptr;
  Loader<2> load2 = nullptr;
  Loader<3> load3 = nullptr;

  template <int Dim>
  Loader<Dim> loader() const {
    if constexpr (Dim == 1)
      return load1;
    else if constexpr (Dim == 2)
      return load2;
    else
      return load3;
  }
  template <int Dim>
  Generator<Dim> generator() const {
    if constexpr (Dim == 1)
      return gen1;
    else if constexpr (Dim == 2)
      return gen2;
    else
      return gen3;
  }
  template <int Dim>
  Analysis<Dim> analysis() const {
    if constexpr (Dim == 1)
      return ana1;
    else if constexpr (Dim == 2)
      return ana2;
    else
      return ana3;
  }
};

#define KSPH_GEN(f) f<1>, f<2>, f<3>
#define KSPH_NO_ANALYSIS nullptr, nullptr, nullptr

inline const std::vector<SceneKind>& scene_kinds() {
  static const std::vector<SceneKind> kinds = {
      {"shock_tube", "any Riemann problem along x (1D, or planar 2D/3D), L1 vs the exact solution",
       KSPH_GEN(generate_shock_tube), KSPH_GEN(analyze_shock_tube)},
      {"kelvin_helmholtz", "2D shear layer: the seed's sharp variant or McNally et al. (2012)",
       KSPH_GEN(generate_kelvin_helmholtz), KSPH_NO_ANALYSIS},
      {"gresho_vortex", "2D steady Gresho-Chan vortex, L1 of v_phi vs the initial state",
       KSPH_GEN(generate_gresho), KSPH_GEN(analyze_gresho)},
      {"sedov_blast", "2D/3D point explosion, shock radius vs Sedov-Taylor", KSPH_GEN(generate_sedov),
       KSPH_GEN(analyze_sedov), true},
      {"noh", "2D/3D Noh implosion, density vs the exact solution", KSPH_GEN(generate_noh),
       KSPH_GEN(analyze_noh), true},
      {"equilibrium_gas", "periodic box with Maxwell-distributed velocities (the seed's fig. 3)",
       KSPH_GEN(generate_equilibrium_gas), KSPH_NO_ANALYSIS},
      {"square_test", "2D dense square in pressure equilibrium (must stay square)",
       KSPH_GEN(generate_square_test), KSPH_NO_ANALYSIS},
      {"particles_file", "your own initial conditions: an HDF5 file in the GADGET/SWIFT layout", nullptr,
       nullptr, nullptr, KSPH_GEN(analyze_particles_file), false, KSPH_GEN(load_particles_file)},
  };
  return kinds;
}

#undef KSPH_GEN
#undef KSPH_NO_ANALYSIS

// Whether kind `name` runs individual steps by default (false for unknown kinds:
// find_scene_kind names those).
inline bool kind_runs_individual_steps(const std::string& name) {
  for (const auto& k : scene_kinds())
    if (name == k.name) return k.individual_steps;
  return false;
}

inline const SceneKind& find_scene_kind(SceneDoc& doc, const std::string& kind) {
  for (const auto& k : scene_kinds())
    if (kind == k.name) return k;
  std::string names;
  for (const auto& k : scene_kinds()) names += std::string(names.empty() ? "" : ", ") + k.name;
  throw SceneError(doc.where("scene.kind") + "key 'scene.kind': unknown kind '" + kind +
                   "' (known: " + names + ")");
}

}  // namespace ksph
