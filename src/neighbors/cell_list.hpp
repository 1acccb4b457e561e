#pragma once
// Counting-sort cell list: cell index per particle -> per-cell counts (atomics)
// -> exclusive parallel_scan offsets -> scatter into a permutation, sorted by
// particle index within each cell so the order never depends on thread timing.
// Views grow only when the particle or cell count grows.
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "core/types.hpp"
#include "neighbors/cell_grid.hpp"

namespace ksph {

template <int Dim, class Space = Kokkos::DefaultExecutionSpace>
class CellList {
 public:
  using Index = IndexView<Space>;

  // Bins the first n particles of x. Throws std::invalid_argument on NaN/inf
  // positions or positions outside the box (the drift wraps periodic axes).
  // A particle exactly on the upper face of a periodic axis is moved to the
  // lower face, so every particle lies inside its cell. With ids, each cell's
  // particles are in id order (the same order whichever rank or slot they came
  // from); without, in index order.
  void build(const CellGrid<Dim>& grid, const CoordView<Dim, Space>& x, std::size_t n,
             const IdView<Space>& ids = IdView<Space>()) {
    grid_ = grid;
    n_ = n;
    reordered_ = false;
    grow(n, static_cast<std::size_t>(grid.total));
    check_positions(grid, x, static_cast<int>(n));
    detail_build(grid, x, static_cast<int>(n), ids);
  }

  // Call after ParticleSet::reorder(permutation()): particle k now sits in slot k.
  void mark_reordered() { reordered_ = true; }
  bool reordered() const { return reordered_; }

  // How many slots hold a particle other than their own index: 0 means the
  // particles are already in cell order. The neighbour loop visits candidates
  // in slot order either way, so whether one reorders changes speed, never results.
  // Lists those slots too (moved()): a reorder then copies only them.
  int displaced() {
    const auto perm = perm_;
    const auto moved = moved_;
    int count = 0;
    Kokkos::parallel_scan(
        "ksph::cells::displaced", Kokkos::RangePolicy<Space>(0, n_),
        KOKKOS_LAMBDA(int k, int& c, bool final) {
          if (perm(k) == k) return;
          if (final) moved(c) = k;
          ++c;
        },
        count);
    return count;
  }
  // The slots displaced() found (valid until the next build).
  const Index& moved() const { return moved_; }

  const CellGrid<Dim>& grid() const { return grid_; }
  std::size_t size() const { return n_; }
  int cell_count() const { return grid_.total; }
  // cell of each particle (in the order the particles had at build time)
  auto cell_index() const { return Kokkos::subview(cell_of_, std::pair<std::size_t, std::size_t>(0, n_)); }
  auto counts() const {
    return Kokkos::subview(counts_, std::pair<std::size_t, std::size_t>(0, grid_.total));
  }
  // offsets(c) .. offsets(c+1) are cell c's slots; offsets(cell_count()) == size()
  auto offsets() const {
    return Kokkos::subview(offsets_, std::pair<std::size_t, std::size_t>(0, grid_.total + 1));
  }
  // slot k -> index of the particle in it (build-time order)
  auto permutation() const { return Kokkos::subview(perm_, std::pair<std::size_t, std::size_t>(0, n_)); }

  // Public only because nvcc forbids device lambdas in private member functions.
  void check_positions(const CellGrid<Dim>& g, const CoordView<Dim, Space>& x, int n) const {
    int first_bad = n;
    Kokkos::parallel_reduce(
        "ksph::cells::check", Kokkos::RangePolicy<Space>(0, n),
        KOKKOS_LAMBDA(int i, int& bad) {
          bool ok = true;
          for (int d = 0; d < Dim; ++d) {
            const double xi = x(i, d);
            ok = ok && math::is_finite(xi) && xi >= g.lo[d] && xi <= g.lo[d] + g.extent[d];
          }
          if (!ok && i < bad) bad = i;
        },
        Kokkos::Min<int>(first_bad));
    if (first_bad < n) {
      // error path only: copy every position (a strided row cannot cross memory spaces)
      auto hx = Kokkos::create_mirror_view(x);
      Kokkos::deep_copy(hx, x);
      std::ostringstream msg;
      msg << "neighbour search: particle " << first_bad << " has position (";
      for (int d = 0; d < Dim; ++d) msg << (d ? ", " : "") << hx(first_bad, d);
      msg << "), which is not a finite point inside the box [";
      for (int d = 0; d < Dim; ++d) msg << (d ? ", " : "") << g.lo[d] << ".." << g.lo[d] + g.extent[d];
      msg << "]";
      throw std::invalid_argument(msg.str());
    }
  }

  // The cell of particle i, CellGrid::cell_of's (a position on the upper face
  // of a periodic axis is moved to the lower face, where its cell is).
  KOKKOS_INLINE_FUNCTION static int cell_of_particle(const CellGrid<Dim>& g, const CoordView<Dim, Space>& x,
                                                     int i) {
    int c[Dim];
    for (int d = 0; d < Dim; ++d) {
      const double xd = x(i, d), on = g.on_grid(xd, d);
      if (on != xd) x(i, d) = on;
      c[d] = g.coord(on, d);
    }
    return g.linear(c);
  }

  // Chunk ch's particles [b, e) in count and scatter: kRun of them for a CPU thread (runs), one for a GPU's.
  KOKKOS_INLINE_FUNCTION static void chunk_bounds(bool runs, int ch, int n, int& b, int& e) {
    b = runs ? ch * kRun : ch;
    e = runs ? (b + kRun < n ? b + kRun : n) : ch + 1;
  }

  void detail_build(const CellGrid<Dim>& g, const CoordView<Dim, Space>& x, int n, const IdView<Space>& ids) {
    const int nc = g.total;
    auto cell_of = cell_of_;
    auto counts = counts_;
    auto offsets = offsets_;
    auto cursor = cursor_;
    auto perm = perm_;
    Kokkos::parallel_for(
        "ksph::cells::zero", Kokkos::RangePolicy<Space>(0, nc), KOKKOS_LAMBDA(int c) {
          counts(c) = 0;
          cursor(c) = 0;
        });
    // On CPUs the particles mostly arrive in cell order (the last substep's), so
    // a thread takes a chunk and adds each run of one cell with one atomic (an
    // atomic per particle was 6 % of a Sedov 3D run at 100^3); a GPU thread takes one.
    constexpr bool runs = std::is_same<typename Space::memory_space, Kokkos::HostSpace>::value;
    const int chunks = runs ? (n + kRun - 1) / kRun : n;
    Kokkos::parallel_for(
        "ksph::cells::count", Kokkos::RangePolicy<Space>(0, chunks), KOKKOS_LAMBDA(int ch) {
          int b, e;
          chunk_bounds(runs, ch, n, b, e);
          int run_cell = -1, run = 0;
          for (int i = b; i < e; ++i) {
            const int idx = cell_of_particle(g, x, i);
            cell_of(i) = idx;
            if (idx != run_cell) {
              if (run) Kokkos::atomic_add(&counts(run_cell), run);
              run_cell = idx, run = 0;
            }
            ++run;
          }
          if (run) Kokkos::atomic_add(&counts(run_cell), run);
        });
    Kokkos::parallel_scan(
        "ksph::cells::offset_scan", Kokkos::RangePolicy<Space>(0, nc + 1),
        KOKKOS_LAMBDA(int c, int& sum, bool final) {
          const int cnt = c < nc ? counts(c) : 0;
          if (final) offsets(c) = sum;
          sum += cnt;
        });
    Kokkos::parallel_for(
        "ksph::cells::scatter", Kokkos::RangePolicy<Space>(0, chunks), KOKKOS_LAMBDA(int ch) {
          int b, e;
          chunk_bounds(runs, ch, n, b, e);
          for (int i = b; i < e;) {
            const int c = cell_of(i);
            int j = i + 1;
            while (j < e && cell_of(j) == c) ++j;
            const int at = offsets(c) + Kokkos::atomic_fetch_add(&cursor(c), j - i);
            for (int k = i; k < j; ++k) perm(at + (k - i)) = k;
            i = j;
          }
        });
    // Insertion sort per cell (cells hold tens of particles): deterministic order.
    const bool by_id = ids.extent(0) > 0;
    Kokkos::parallel_for(
        "ksph::cells::sort", Kokkos::RangePolicy<Space>(0, nc), KOKKOS_LAMBDA(int c) {
          const int b = offsets(c), e = offsets(c + 1);
          for (int k = b + 1; k < e; ++k) {
            const int v = perm(k);
            int m = k - 1;
            while (m >= b && (by_id ? ids(perm(m)) > ids(v) : perm(m) > v)) {
              perm(m + 1) = perm(m);
              --m;
            }
            perm(m + 1) = v;
          }
        });
  }

 private:
  void grow(std::size_t n, std::size_t nc) {
    if (cell_of_.extent(0) < n) {
      cell_of_ = Index(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::cells::cell_of"), n);
      perm_ = Index(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::cells::permutation"), n);
      moved_ = Index(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::cells::moved"), n);
    }
    if (counts_.extent(0) < nc) {
      counts_ = Index("ksph::cells::counts", nc);
      cursor_ = Index("ksph::cells::cursor", nc);
      offsets_ = Index("ksph::cells::offsets", nc + 1);
    }
  }

  static constexpr int kRun = 512;  // particles per CPU thread's chunk in count and scatter
  CellGrid<Dim> grid_{};
  std::size_t n_ = 0;
  bool reordered_ = false;
  Index cell_of_, counts_, cursor_, offsets_, perm_, moved_;
};

}  // namespace ksph
