#pragma once
// Initial conditions on the host: what a generator produces and a ParticleSet
// is loaded from. rho is the density the generator intends (it sets u or A
// from P); the SPH density is computed by the solver.
#include <array>
#include <cstddef>
#include <vector>

#include "core/box.hpp"

namespace ksph {

template <int Dim>
struct InitialConditions {
  Box<Dim> box;
  std::vector<std::array<double, Dim>> x, v;
  std::vector<double> m, rho, P, h;

  std::size_t size() const { return x.size(); }
  void add(const std::array<double, Dim>& pos, const std::array<double, Dim>& vel, double mass,
           double density, double pressure, double smoothing) {
    x.push_back(pos);
    v.push_back(vel);
    m.push_back(mass);
    rho.push_back(density);
    P.push_back(pressure);
    h.push_back(smoothing);
  }
};

}  // namespace ksph
