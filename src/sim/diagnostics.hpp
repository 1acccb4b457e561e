#pragma once
// Global sums and ranges over the particles: conservation and health checks.
#include <array>

namespace ksph {

struct Diagnostics {
  double time = 0, dt = 0;
  double kinetic = 0, thermal = 0, mass = 0;
  std::array<double, 3> momentum{};
  double h_min = 0, h_max = 0;
  double nnb_min = 0, nnb_max = 0;
  int h_unconverged = 0;
  double total() const { return kinetic + thermal; }
};

}  // namespace ksph
