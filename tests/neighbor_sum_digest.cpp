// Prints a bit-exact digest of a density-like neighbour sum. CTest runs it with
// 1 and 2 OpenMP threads and requires the same digest (gather-style loop, no atomics).
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

#include "core/particle_set.hpp"
#include "neighbors/neighbor_loop.hpp"

namespace {
constexpr int D = 3;
using Space = Kokkos::DefaultExecutionSpace;

struct KernelSum : ksph::AllParticles {
  using value_type = double;
  double h2;
  ksph::ScalarView<Space> m, out;
  KOKKOS_INLINE_FUNCTION void interact(int, int j, const double (&)[D], double r2, int, double& acc) const {
    const double q2 = r2 / h2;
    if (q2 < 1.0) acc += m(j) * (1.0 - q2) * (1.0 - q2) * (1.0 + 0.3 * ksph::math::sqrt(q2));
  }
  KOKKOS_INLINE_FUNCTION void finish(int i, const double& acc) const { out(i) = acc; }
};
}  // namespace

int main(int argc, char** argv) {
  Kokkos::ScopeGuard guard(argc, argv);
  const int n = 20000;
  ksph::Box<D> box;
  for (int d = 0; d < D; ++d) box.lo[d] = 0, box.extent[d] = 1, box.periodic[d] = d != 1;
  ksph::ParticleSet<D, Space> ps(n, ksph::FieldSet{}.add(ksph::Scalar::Density));
  auto x = Kokkos::create_mirror_view(ps.position());
  auto m = Kokkos::create_mirror_view(ps.mass());
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(0, 1);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) x(i, d) = U(rng);
    m(i) = 1.0 + 1e-3 * U(rng);
  }
  Kokkos::deep_copy(ps.position(), x);
  Kokkos::deep_copy(ps.mass(), m);
  const double h = 0.09;
  ksph::CellList<D, Space> cells;
  cells.build(ksph::make_cell_grid(box, h, n), ps.position(), n);
  ps.reorder(cells.permutation());
  cells.mark_reordered();
  ksph::for_each_neighbor("digest::sum", cells, ps.position(),
                          KernelSum{{}, h * h, ps.mass(), ps.scalar(ksph::Scalar::Density)});
  auto rho = Kokkos::create_mirror_view(ps.scalar(ksph::Scalar::Density));
  Kokkos::deep_copy(rho, ps.scalar(ksph::Scalar::Density));
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a over the bytes, in cell order
  for (int i = 0; i < n; ++i) {
    unsigned char b[8];
    std::memcpy(b, &rho(i), 8);
    for (unsigned char c : b) hash = (hash ^ c) * 1099511628211ull;
  }
  std::printf("threads=%d digest=%016llx\n", Space().concurrency(), static_cast<unsigned long long>(hash));
  return 0;
}
