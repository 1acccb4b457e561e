// Prints a bit-exact digest of a density-like neighbour sum. CTest runs it with
// 1 and 2 OpenMP threads and requires the same digest (gather-style loop, no atomics).
#include <Kokkos_Core.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

#include "core/kokkos_args.hpp"
#include "core/particle_set.hpp"
#include "neighbors/neighbor_loop.hpp"

namespace {
constexpr int D = 3;
using Space = Kokkos::DefaultExecutionSpace;

// A density-like sum through the production evaluator contract and loop shape.
struct KernelSum {
  static constexpr int n_sum = 1, n_max = 0, n_j = 1;
  struct I {};
  double h;
  ksph::ScalarView<Space> m, out;
  KOKKOS_INLINE_FUNCTION I load_i(int) const { return {}; }
  KOKKOS_INLINE_FUNCTION double radius(int, const I&) const { return h; }
  const ksph::Real* j_field(int) const { return m.data(); }
  KOKKOS_FORCEINLINE_FUNCTION void pair(const I&, const ksph::Real (&jv)[1], const ksph::Real (&)[D],
                                        ksph::Real r2, int, ksph::Real (&sum)[1], ksph::Real (&)[1]) const {
    const ksph::Real q2 = r2 / ksph::Real(h * h);
    sum[0] = jv[0] * (1 - q2) * (1 - q2) * (1 + ksph::Real(0.3) * ksph::math::sqrt(q2));
  }
  KOKKOS_INLINE_FUNCTION void finish(int i, const I&, const ksph::SumsOf<KernelSum>& acc) const {
    out(i) = acc.sum[0];
  }
};
}  // namespace

int main(int argc, char** argv) {
  ksph::KokkosArgs args(argc, argv);
  Kokkos::ScopeGuard guard(args.argc(), args.argv());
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
  ksph::for_each_neighbor<ksph::DefaultShapes<Space>::density>(
      "digest::sum", cells, ps.position(), KernelSum{h, ps.mass(), ps.scalar(ksph::Scalar::Density)},
      ksph::ActiveSet<Space>::all(n));
  auto rho = Kokkos::create_mirror_view(ps.scalar(ksph::Scalar::Density));
  Kokkos::deep_copy(rho, ps.scalar(ksph::Scalar::Density));
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a over the bytes, in cell order
  for (int i = 0; i < n; ++i) {
    unsigned char b[sizeof(ksph::Real)];
    std::memcpy(b, &rho(i), sizeof b);
    for (unsigned char c : b) hash = (hash ^ c) * 1099511628211ull;
  }
  std::printf("threads=%d digest=%016llx\n", Space().concurrency(), static_cast<unsigned long long>(hash));
  return 0;
}
