#pragma once
// A box of uniform density and pressure: particles on a cubic lattice, or the
// lattice jittered by a fraction of its spacing (a glass-like disorder), or
// uniformly random. Velocities are zero; callers set them.
#include <cmath>
#include <random>
#include <stdexcept>

#include "sim/initial_conditions.hpp"

namespace ksph {

enum class Placement { Lattice, Jittered, Random };

template <int Dim>
InitialConditions<Dim> make_uniform_box(const Box<Dim>& box, int n_per_unit_length, double rho, double P,
                                        Placement placement = Placement::Lattice, double jitter = 0.3,
                                        unsigned seed = 1, double eta = 1.2) {
  box.validate();
  if (n_per_unit_length < 1) throw std::invalid_argument("uniform box: resolution must be >= 1");
  std::array<int, Dim> n{};
  std::array<double, Dim> s{};
  int total = 1;
  double cell = 1.0;
  for (int d = 0; d < Dim; ++d) {
    n[d] = std::max(1, static_cast<int>(std::lround(box.extent[d] * n_per_unit_length)));
    s[d] = box.extent[d] / n[d];
    total *= n[d];
    cell *= s[d];
  }
  const double m = rho * box.volume() / total;
  const double h = eta * std::pow(cell, 1.0 / Dim);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  InitialConditions<Dim> ic;
  ic.box = box;
  for (int idx = 0; idx < total; ++idx) {
    std::array<double, Dim> x{}, v{};
    int r = idx;
    for (int d = 0; d < Dim; ++d) {
      const int c = r % n[d];
      r /= n[d];
      switch (placement) {
        case Placement::Lattice:
          x[d] = box.lo[d] + (c + 0.5) * s[d];
          break;
        case Placement::Jittered:
          x[d] = box.lo[d] + (c + 0.5 + jitter * U(rng)) * s[d];
          break;
        case Placement::Random:
          x[d] = box.lo[d] + (U(rng) + 0.5) * box.extent[d];
          break;
      }
    }
    ic.add(x, v, m, rho, P, h);
  }
  return ic;
}

}  // namespace ksph
