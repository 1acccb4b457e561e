#pragma once
// L1 error norms of particle fields against a reference solution:
//   L1(q) = (1/N) sum_i |q_i - q_exact(x_i)|        (SPH-EXA's convention)
//   normalised: L1(q) / max_i |q_exact(x_i)|       (Price / splash)
// over the particles whose coordinate lies in [lo, hi].
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "analysis/riemann.hpp"

namespace ksph {

struct L1Errors {
  std::size_t count = 0;
  double rho = 0, v = 0, P = 0;              // mean absolute errors
  double rho_rel = 0, v_rel = 0, P_rel = 0;  // normalised by max |exact|
};

// x, rho, v, P: one entry per particle (v the component along the tube).
inline L1Errors l1_errors(const std::vector<double>& x, const std::vector<double>& rho,
                          const std::vector<double>& v, const std::vector<double>& P,
                          const std::function<GasState(double)>& exact, double lo, double hi) {
  L1Errors e;
  double max_rho = 0, max_v = 0, max_P = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < lo || x[i] > hi) continue;
    const GasState s = exact(x[i]);
    e.rho += std::fabs(rho[i] - s.rho);
    e.v += std::fabs(v[i] - s.v);
    e.P += std::fabs(P[i] - s.P);
    max_rho = std::max(max_rho, std::fabs(s.rho));
    max_v = std::max(max_v, std::fabs(s.v));
    max_P = std::max(max_P, std::fabs(s.P));
    ++e.count;
  }
  if (e.count == 0) return e;
  e.rho /= e.count, e.v /= e.count, e.P /= e.count;
  e.rho_rel = max_rho > 0 ? e.rho / max_rho : 0;
  e.v_rel = max_v > 0 ? e.v / max_v : 0;
  e.P_rel = max_P > 0 ? e.P / max_P : 0;
  return e;
}

}  // namespace ksph
