// Neighbour-search benchmark: bin + reorder, and one density pass (the
// production evaluator, fixed h, cubic spline at ~55 neighbours) in a periodic
// 3D box of random particles, through each CPU loop shape; with the candidates
// the windows visit per neighbour. One CSV row per case on stdout.
//
//   bench_neighbors [--kokkos-threads=T] N [N...]
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/kokkos_args.hpp"
#include "neighbors/candidate_stats.hpp"
#include "physics/density.hpp"
#include "physics/kernels.hpp"

namespace {
constexpr int D = 3;
using Space = Kokkos::DefaultHostExecutionSpace;  // the CPU loop shapes run on the host
using K = ksph::CubicSpline<D>;
using Eval = ksph::DensityEval<D, Space, K, false, false>;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Support {
  double R;
  KOKKOS_INLINE_FUNCTION double operator()(int) const { return R; }
  KOKKOS_INLINE_FUNCTION bool operator()(int, int, double r2) const { return r2 < R * R; }
};

template <ksph::LoopShape Shape>
double time_pass(const Eval& ev, const ksph::CellList<D, Space>& cells, const ksph::ParticleSet<D, Space>& ps,
                 int reps) {
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    Kokkos::fence();
    const auto t0 = std::chrono::steady_clock::now();
    ksph::for_each_neighbor<Shape>("bench::density", cells, ps.position(), ev,
                                   ksph::ActiveSet<Space>::all(static_cast<int>(ps.size())));
    Kokkos::fence();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

void run_case(int n, int reps) {
  ksph::Box<D> box;
  for (int d = 0; d < D; ++d) box.lo[d] = 0, box.extent[d] = 1, box.periodic[d] = true;
  ksph::ParticleSet<D, Space> ps(n, ksph::FieldSet{}
                                        .add(ksph::Scalar::Density)
                                        .add(ksph::Scalar::SmoothingLength)
                                        .add(ksph::Scalar::NeighborCount));
  {
    auto x = Kokkos::create_mirror_view(ps.position());
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> U(0, 1);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < D; ++d) x(i, d) = U(rng);
    Kokkos::deep_copy(ps.position(), x);
    Kokkos::deep_copy(ps.mass(), 1.0 / n);
  }
  // 4/3 pi (2h)^3 n = 55 neighbours
  const double support = std::cbrt(55.0 / (4.0 / 3.0 * M_PI * n));
  Kokkos::deep_copy(ps.scalar(ksph::Scalar::SmoothingLength), support / K::radius);
  ksph::CellList<D, Space> cells;
  double t_build = 1e30;
  for (int r = 0; r < reps; ++r) {
    Kokkos::fence();
    const auto t0 = std::chrono::steady_clock::now();
    cells.build(ksph::make_cell_grid(box, support, n), ps.position(), n);
    if (cells.displaced() > 0) ps.reorder(cells.permutation());
    cells.mark_reordered();
    Kokkos::fence();
    t_build = std::min(t_build, seconds_since(t0));
  }
  ksph::IndexView<Space> state("state", n);
  const Eval ev{ksph::FluidViews<D, Space>::from(ps), state, {}, {}, 1, 1e30, 1e-4, false};
  const double t_win = time_pass<ksph::LoopShape::Windows>(ev, cells, ps, reps);
  const double t_list = time_pass<ksph::LoopShape::CompactList>(ev, cells, ps, reps);
  const Support sup{support};
  const auto st = ksph::candidate_stats(cells, ps.position(), sup, sup);
  double mean_rho = 0;
  auto rho = ps.scalar(ksph::Scalar::Density);
  Kokkos::parallel_reduce(
      "bench::mean", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i, double& s) { s += rho(i); },
      mean_rho);
  std::printf("%d,%d,%.6f,%.6f,%.6f,%.4e,%.4e,%.3f,%.2f,%.4f\n", Space().concurrency(), n, t_build, t_win,
              t_list, n / t_win, n / t_list, st.per_neighbour(), st.neighbours / n, mean_rho / n);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  ksph::KokkosArgs args(argc, argv);
  Kokkos::ScopeGuard guard(args.argc(), args.argv());
  argc = args.argc();
  argv = args.argv();
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) sizes.push_back(static_cast<int>(std::stod(argv[a])));
  if (sizes.empty()) sizes = {10000, 100000, 1000000};
  std::printf(
      "threads,n,build_reorder_s,density_windows_s,density_compact_s,windows_particles_per_s,"
      "compact_particles_per_s,candidates_per_neighbour,neighbours,mean_rho\n");
  for (int n : sizes) run_case(n, n >= 1000000 ? 2 : 5);
  return 0;
}
