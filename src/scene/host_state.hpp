#pragma once
// The particle state on the host at the end of a run, for analysis.
#include <array>
#include <vector>

namespace ksph {

template <int Dim>
struct HostState {
  double time = 0;
  std::array<std::vector<double>, Dim> x, v;
  std::vector<double> m, rho, P, u, h;
};

}  // namespace ksph
