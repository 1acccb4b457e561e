#pragma once
// Scene kinds on uniform backgrounds:
//  equilibrium_gas: the seed's fig. 3, a periodic box whose particle velocities
//    follow a Maxwell distribution with dispersion sigma per component.
//  square_test (2D): a dense square (rho 4 inside, 1 outside, equal masses) in
//    pressure equilibrium (P = 2.5), optionally advected; it must stay square.
#include <cmath>
#include <random>

#include "scene/box_keys.hpp"
#include "scene/generators/lattice.hpp"
#include "scene/scene.hpp"
#include "scene/uniform_box.hpp"

namespace ksph {

template <int Dim>
InitialConditions<Dim> generate_equilibrium_gas(SceneDoc& doc, const Scene& scene) {
  std::array<double, Dim> lo, hi;
  lo.fill(0.0), hi.fill(1.0);
  const Box<Dim> box = read_box<Dim>(doc, lo, hi, {"periodic"});
  const int n = static_cast<int>(doc.get_int("initial.n", Dim == 1 ? 400 : (Dim == 2 ? 48 : 16), 1));
  const double rho = doc.get_double_in("initial.rho", 1.0, 0.0, 1e300);
  const double P = doc.get_double_in("initial.P", 1.0, 0.0, 1e300);
  const double sigma = doc.get_double_in("initial.velocity_dispersion", 0.1, 0.0, 1e300, true);
  const long seed = doc.get_int("initial.seed", 1, 0);
  const double eta = initial_eta(scene);
  auto ic = make_uniform_box<Dim>(box, n, rho, P, Placement::Jittered, 0.2, static_cast<unsigned>(seed), eta);
  std::mt19937_64 rng(static_cast<unsigned>(seed) + 17);
  std::normal_distribution<double> N(0.0, sigma);
  std::array<double, Dim> mean{};
  for (auto& v : ic.v)
    for (int d = 0; d < Dim; ++d) v[d] = N(rng), mean[d] += v[d] / ic.size();
  for (auto& v : ic.v)
    for (int d = 0; d < Dim; ++d) v[d] -= mean[d];  // no bulk motion
  return ic;
}

template <int Dim>
InitialConditions<Dim> generate_square_test(SceneDoc& doc, const Scene& scene) {
  if constexpr (Dim != 2) {
    throw SceneError(doc.file() + ": kind 'square_test' is two-dimensional (scene.dimension = 2)");
  } else {
    const Box<2> box = read_box<2>(doc, {0.0, 0.0}, {1.0, 1.0}, {"periodic"});
    const int n = static_cast<int>(doc.get_int("initial.n", 32, 1));  // outside lattice per unit length
    const double P = doc.get_double_in("initial.P", 2.5, 0.0, 1e300);
    const double rho_out = doc.get_double_in("initial.rho_outside", 1.0, 0.0, 1e300);
    const auto vel = read_axes<2>(doc, "initial.velocity", {0.0, 0.0});
    const double eta = initial_eta(scene);
    // equal masses: the inside lattice is twice as fine, so rho_in = 4 rho_out
    const double cell = lattice_cell_volume<2>(box, n), m = rho_out * cell;
    InitialConditions<2> ic;
    ic.box = box;
    auto inside = [&](const std::array<double, 2>& x) {
      return std::fabs(x[0] - box.lo[0] - 0.5 * box.extent[0]) < 0.25 * box.extent[0] &&
             std::fabs(x[1] - box.lo[1] - 0.5 * box.extent[1]) < 0.25 * box.extent[1];
    };
    for_each_lattice_point<2>(box, n, [&](const std::array<double, 2>& x) {
      if (!inside(x)) ic.add(x, vel, m, rho_out, P, eta * std::sqrt(cell));
    });
    for_each_lattice_point<2>(box, 2.0 * n, [&](const std::array<double, 2>& x) {
      if (inside(x)) ic.add(x, vel, m, 4.0 * rho_out, P, eta * std::sqrt(cell / 4.0));
    });
    return ic;
  }
}

}  // namespace ksph
