#pragma once
// Helpers for generators: a lattice filling a box region, per-axis spacing.
#include <array>
#include <cmath>
#include <functional>

#include "core/box.hpp"

namespace ksph {

// Calls f(position) for every cell centre of an n-per-unit-length lattice over box.
template <int Dim>
void for_each_lattice_point(const Box<Dim>& box, double per_unit_length,
                            const std::function<void(const std::array<double, Dim>&)>& f) {
  std::array<int, Dim> n{};
  long total = 1;
  for (int d = 0; d < Dim; ++d) {
    n[d] = std::max(1, static_cast<int>(std::lround(box.extent[d] * per_unit_length)));
    total *= n[d];
  }
  for (long idx = 0; idx < total; ++idx) {
    std::array<double, Dim> x{};
    long r = idx;
    for (int d = 0; d < Dim; ++d) {
      x[d] = box.lo[d] + (r % n[d] + 0.5) * box.extent[d] / n[d];
      r /= n[d];
    }
    f(x);
  }
}

// Volume per lattice point.
template <int Dim>
double lattice_cell_volume(const Box<Dim>& box, double per_unit_length) {
  double v = 1;
  for (int d = 0; d < Dim; ++d)
    v *= box.extent[d] / std::max(1.0, std::round(box.extent[d] * per_unit_length));
  return v;
}

}  // namespace ksph
