#pragma once
// Scene kind "kelvin_helmholtz" (2D), two variants:
//  seed:    the seed report's section 5.2: uniform density, v_x = +v above y = 1/2
//           and -v below, walls top and bottom, periodic in x; no converged answer.
//  mcnally: the smoothed, well-posed setup of McNally, Lyra & Passy (2012):
//           periodic [0,1]^2, rho 1 | 2, v_x 0.5 | -0.5, P 2.5, seed v_y = 0.01 sin(4 pi x).
//           Equal spacing, masses follow the density profile.
#include <cmath>

#include "scene/box_keys.hpp"
#include "scene/generators/lattice.hpp"
#include "scene/scene.hpp"
#include "sim/initial_conditions.hpp"

namespace ksph {

template <int Dim>
InitialConditions<Dim> generate_kelvin_helmholtz(SceneDoc& doc, const Scene& scene) {
  if constexpr (Dim != 2) {
    throw SceneError(doc.file() + ": kind 'kelvin_helmholtz' is two-dimensional (scene.dimension = 2)");
  } else {
    const std::string variant = doc.get_choice("initial.variant", "mcnally", {"mcnally", "seed"});
    const bool seed = variant == "seed";
    const Box<2> box = read_box<2>(
        doc, {0.0, 0.0}, {1.0, 1.0},
        seed ? std::vector<std::string>{"periodic", "wall"} : std::vector<std::string>{"periodic"});
    const double n = static_cast<double>(doc.get_int("initial.n", seed ? 100 : 64, 1));
    const double P = doc.get_double_in("initial.P", 2.5, 0.0, 1e300);
    const double cell = lattice_cell_volume<2>(box, n);
    const double eta = initial_eta(scene);
    InitialConditions<2> ic;
    ic.box = box;
    if (seed) {
      const double v = doc.get_double("initial.velocity", 5.0);
      const double rho = doc.get_double_in("initial.rho", 1.0, 0.0, 1e300);
      const double ymid = box.lo[1] + 0.5 * box.extent[1];
      for_each_lattice_point<2>(box, n, [&](const std::array<double, 2>& x) {
        ic.add(x, {x[1] > ymid ? v : -v, 0.0}, rho * cell, rho, P, eta * std::sqrt(cell));
      });
    } else {
      const double rho1 = doc.get_double_in("initial.rho1", 1.0, 0.0, 1e300);
      const double rho2 = doc.get_double_in("initial.rho2", 2.0, 0.0, 1e300);
      const double U1 = doc.get_double("initial.U1", 0.5), U2 = doc.get_double("initial.U2", -0.5);
      const double L = doc.get_double_in("initial.L", 0.025, 0.0, 1e300);
      const double amp = doc.get_double("initial.perturbation", 0.01);
      const double rm = 0.5 * (rho1 - rho2), um = 0.5 * (U1 - U2);
      for_each_lattice_point<2>(box, n, [&](const std::array<double, 2>& x) {
        const double y = (x[1] - box.lo[1]) / box.extent[1];
        double rho, vx;
        if (y < 0.25)
          rho = rho1 - rm * std::exp((y - 0.25) / L), vx = U1 - um * std::exp((y - 0.25) / L);
        else if (y < 0.5)
          rho = rho2 + rm * std::exp((0.25 - y) / L), vx = U2 + um * std::exp((0.25 - y) / L);
        else if (y < 0.75)
          rho = rho2 + rm * std::exp((y - 0.75) / L), vx = U2 + um * std::exp((y - 0.75) / L);
        else
          rho = rho1 - rm * std::exp((0.75 - y) / L), vx = U1 - um * std::exp((0.75 - y) / L);
        const double vy = amp * std::sin(4.0 * M_PI * (x[0] - box.lo[0]) / box.extent[0]);
        ic.add(x, {vx, vy}, rho * cell, rho, P, eta * std::sqrt(cell));
      });
    }
    return ic;
  }
}

}  // namespace ksph
