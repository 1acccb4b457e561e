#pragma once
// The particle state on the host at the end of a run, for analysis.
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/box.hpp"

namespace ksph {

template <int Dim>
struct HostState {
  Box<Dim> box;
  double time = 0;
  std::array<std::vector<double>, Dim> x, v;
  std::vector<double> m, rho, P, u, h;
};

// What a scene kind's analysis gives back: errors against the exact or
// reference solution (summary.json "errors"), and extra files for the run
// folder (name, contents; written atomically), such as the exact profile.
struct AnalysisResult {
  std::map<std::string, double> errors;
  std::vector<std::pair<std::string, std::string>> files;
};

}  // namespace ksph
