// Neighbour-search benchmark: build (bin + scan + reorder) and a cubic-spline
// density sum at ~55 neighbours in a periodic 3D box of random particles, with
// and without the reorder. Writes one CSV row per case to stdout.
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

#include "core/particle_set.hpp"
#include "neighbors/neighbor_loop.hpp"
#include "physics/kernels.hpp"

namespace {
constexpr int D = 3;
using Space = Kokkos::DefaultExecutionSpace;
using K = ksph::CubicSpline<D>;

struct DensitySum : ksph::AllParticles {
  using value_type = double;
  double h, inv_h, support2;
  ksph::ScalarView<Space> m, rho;
  KOKKOS_INLINE_FUNCTION void interact(int, int j, const double (&)[D], double r2, int, double& acc) const {
    if (r2 < support2) acc += m(j) * K::w(ksph::math::sqrt(r2) * inv_h, inv_h);
  }
  KOKKOS_INLINE_FUNCTION void finish(int i, const double& acc) const { rho(i) = acc; }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void run_case(int n, bool reorder, int reps) {
  ksph::Box<D> box;
  for (int d = 0; d < D; ++d) box.lo[d] = 0, box.extent[d] = 1, box.periodic[d] = true;
  ksph::ParticleSet<D, Space> ps(n, ksph::FieldSet{}
                                        .add(ksph::Scalar::Density)
                                        .add(ksph::Scalar::SmoothingLength)
                                        .add(ksph::Scalar::InternalEnergy)
                                        .add(ksph::Scalar::Pressure)
                                        .add(ksph::Vector::Acceleration));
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
  const double h = support / K::radius;
  ksph::CellList<D, Space> cells;
  const auto grid = ksph::make_cell_grid(box, support, n);
  double t_build = 1e30, t_sum = 1e30;
  for (int r = 0; r < reps; ++r) {
    Kokkos::fence();
    auto t0 = std::chrono::steady_clock::now();
    cells.build(grid, ps.position(), n);
    if (reorder) {
      ps.reorder(cells.permutation());
      cells.mark_reordered();
    }
    Kokkos::fence();
    t_build = std::min(t_build, seconds_since(t0));
    t0 = std::chrono::steady_clock::now();
    ksph::for_each_neighbor(
        "bench::density", cells, ps.position(),
        DensitySum{{}, h, 1.0 / h, support * support, ps.mass(), ps.scalar(ksph::Scalar::Density)});
    Kokkos::fence();
    t_sum = std::min(t_sum, seconds_since(t0));
  }
  // mean density check: a uniform random box has <rho> ~ 1
  double mean_rho = 0;
  auto rho = ps.scalar(ksph::Scalar::Density);
  Kokkos::parallel_reduce(
      "bench::mean", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i, double& s) { s += rho(i); },
      mean_rho);
  std::printf("%d,%d,%s,%.6f,%.6f,%.4e,%.4e,%.4f\n", Space().concurrency(), n, reorder ? "yes" : "no",
              t_build, t_sum, n / t_build, n / t_sum, mean_rho / n);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard guard(argc, argv);
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) sizes.push_back(static_cast<int>(std::stod(argv[a])));
  if (sizes.empty()) sizes = {10000, 100000, 1000000};
  std::printf("threads,n,reorder,build_s,density_s,build_particles_per_s,density_particles_per_s,mean_rho\n");
  for (int n : sizes)
    for (bool reorder : {false, true}) run_case(n, reorder, n >= 1000000 ? 2 : 5);
  return 0;
}
