// Resolution ladder for shock tubes: L1 errors against the exact solution,
// wall time and the convergence order between successive resolutions.
// Writes CSV to stdout.
//
//   shock_tube_ladder [--kokkos-threads=T] PROBLEM METHOD N_LEFT...
//     PROBLEM  sod        Sod, gamma 1.4, [0,1] with walls, x0 0.5, t 0.2, L1 over 0.1..0.9
//              swift_sod  SWIFT's sodShock 1D: gamma 5/3, periodic [0,2], x0 1, t 0.2,
//                         L1 over 0.6..1.4 (N_LEFT = 800 gives SWIFT's 800 | 100)
//     METHOD   default | seed | quintic | cubic
#include <Kokkos_Core.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "analysis/shock_tube_check.hpp"
#include "core/kokkos_args.hpp"
#include "physics/presets.hpp"

int main(int argc, char** argv) {
  ksph::KokkosArgs args(argc, argv);
  Kokkos::ScopeGuard guard(args.argc(), args.argv());
  argc = args.argc();
  argv = args.argv();
  using namespace ksph;
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s PROBLEM METHOD N_LEFT...\n", argv[0]);
    return 2;
  }
  const std::string problem = argv[1], method = argv[2];
  const bool swift = problem == "swift_sod";
  if (!swift && problem != "sod") {
    std::fprintf(stderr, "unknown problem '%s' (sod, swift_sod)\n", problem.c_str());
    return 2;
  }
  const double gamma = swift ? 5.0 / 3.0 : 1.4;
  std::printf("problem,method,threads,n_left,particles,steps,wall_s,L1_rho,L1_v,L1_P,order_rho\n");
  double prev_err = 0, prev_n = 0;
  for (int a = 3; a < argc; ++a) {
    ShockTubeSetup s;
    s.n_left = std::atoi(argv[a]);
    if (swift) s.x_lo = 0, s.x0 = 1, s.x_hi = 2, s.periodic = true;
    const double dx_right = (s.x_hi - s.x0) / (s.n_left / 8.0);
    PhysicsOptions o = default_method(gamma, 1);
    s.eta = o.eta;
    if (method == "seed") {
      o = seed_method(1.2 * dx_right, gamma);
      s.eta = 1.2;
    } else if (method == "quintic") {
      o.kernel = KernelType::Quintic, o.eta = s.eta = 1.0;
    } else if (method == "cubic") {
      o.kernel = KernelType::Cubic, o.eta = s.eta = 1.0;
    } else if (method != "default") {
      std::fprintf(stderr, "unknown method '%s'\n", method.c_str());
      return 2;
    }
    const auto r = swift ? run_shock_tube<1>(s, o, 0.2, 0.6, 1.4) : run_shock_tube<1>(s, o, 0.2, 0.1, 0.9);
    const double order = prev_n > 0 ? std::log(prev_err / r.l1.rho) / std::log(r.particles / prev_n) : NAN;
    std::printf("%s,%s,%d,%d,%zu,%ld,%.3f,%.4e,%.4e,%.4e,%.3f\n", problem.c_str(), method.c_str(),
                Kokkos::DefaultExecutionSpace().concurrency(), s.n_left, r.particles, r.steps, r.wall_seconds,
                r.l1.rho, r.l1.v, r.l1.P, order);
    std::fflush(stdout);
    prev_err = r.l1.rho, prev_n = static_cast<double>(r.particles);
  }
  return 0;
}
