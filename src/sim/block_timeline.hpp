#pragma once
// Individual time steps on a power-of-two timeline (Gadget-2's integer time
// line, Springel 2005 sec. 5; SWIFT's time bins). A block of length DT is
// kBlockTicks ticks; a particle in bin b takes steps of DT / 2^b, that is
// 2^(kMaxBin - b) ticks, each starting on a multiple of its own length, so the
// steps nest and the particles whose step ends at tick t are exactly those
// whose step length divides t. Every particle ends a step at the block's end:
// blocks end synchronised, and output, restart and the last good state happen
// there only.
//
// Each substep: the next tick is the end of the shortest step; every particle
// is drifted (predicted) to it; the particles whose step ends there are due;
// the limiter (Saitoh & Makino 2009) wakes every neighbour of a due particle
// whose step is more than 2^gap times longer (gap 2 by default, 4x; the
// scene's step ratio, PhysicsOptions::step_ratio): its step is cut short and it
// joins the substep's active set, so it gets density, forces and its closing
// kick with the length it actually took (Durier & Dalla Vecchia 2012: the kick
// of a woken particle matches its truncated step, so energy stays conserved).
// The active particles then pick new bins: their own criteria, at most twice
// their last step, at least the neighbours' bin - gap, and only a bin whose
// steps may start at this tick.
//
// The state is two attributes, TimeBin and TimeStep (the last completed step),
// so the reorder into cell order carries them and a snapshot holds them. A
// block starts from TimeStep and the step criteria alone, so a restart from a
// synchronised snapshot continues bitwise.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "neighbors/cell_list.hpp"
#include "neighbors/pair_contract.hpp"
#include "neighbors/windows.hpp"
#include "parallel/comm.hpp"
#include "sim/step_criteria.hpp"

namespace ksph {

using Tick = std::int64_t;
inline constexpr int kMaxBin = 40;  // a block spans at most 2^40 of its shortest steps
inline constexpr Tick kBlockTicks = Tick(1) << kMaxBin;

KOKKOS_INLINE_FUNCTION Tick bin_ticks(int b) { return Tick(1) << (kMaxBin - b); }

// Whether a step of bin b ends at tick t: t is a multiple of its length (a
// power of two: a mask, not the 64-bit division a modulo costs per particle).
KOKKOS_INLINE_FUNCTION bool ends_step(Tick t, int b) { return (t & (bin_ticks(b) - 1)) == 0; }

// The smallest bin whose steps may start at tick t (0 < t <= kBlockTicks).
KOKKOS_INLINE_FUNCTION int aligned_bin(Tick t) {
  int zeros = 0;
  while (zeros < kMaxBin && ((t >> zeros) & 1) == 0) ++zeros;
  return kMaxBin - zeros;
}

// The smallest bin whose step, block / 2^b, is no longer than dt (halving is
// exact in binary, so the shortest particle lands on its own dt exactly);
// kMaxBin + 1 when even the deepest bin is too long.
KOKKOS_INLINE_FUNCTION int bin_for_step(double block, double dt) {
  int b = 0;
  double s = block;
  while (s > dt && b <= kMaxBin) s *= 0.5, ++b;
  return b;
}

// The first tick of the step in bin b that ends at (or, cut short, contains) tick `now`.
KOKKOS_INLINE_FUNCTION Tick step_start(Tick now, int b) { return (now - 1) & ~(bin_ticks(b) - 1); }

// The block: the shortest step doubled while it fits the longest step and the
// time left; when less than two blocks are left, the block is all of it.
inline double block_length(double dt_min, double dt_max, double left) {
  if (dt_min >= left) return left;
  const double cap = std::min(dt_max, left);
  double block = dt_min;
  for (int k = 0; k < kMaxBin && 2.0 * block <= cap; ++k) block *= 2.0;
  return left < 2.0 * block ? left : block;
}

// A particle's step as its criteria give it, at most twice its last step (0: none yet).
template <int Dim, class Space>
KOKKOS_INLINE_FUNCTION double capped_step(const StepCriteria<Dim, Space>& crit, int i, double last) {
  const double d = crit(i);
  return last > 0.0 ? math::min(d, 2.0 * last) : d;
}

// What the summary reports about the steps taken.
struct StepCounts {
  long substeps = 0;
  long updates = 0;  // particles given density, forces and a kick, summed over substeps
  long woken = 0;    // of those, woken by the limiter
  long blocks = 0;
  std::array<long, kMaxBin + 1> per_bin{};  // completed particle steps per bin
};

template <int Dim, class Space>
class BlockTimeline {
 public:
  double block_start() const { return t0_; }
  double block() const { return length_; }
  Tick now() const { return now_; }
  bool synchronised() const { return now_ == kBlockTicks || length_ == 0.0; }
  double time_of(Tick t) const {
    return t == kBlockTicks ? t0_ + length_ : t0_ + length_ * std::ldexp(double(t), -kMaxBin);
  }
  // The counts so far (the steps per bin are counted on the device: copied here, not every substep).
  StepCounts counts() const {
    StepCounts c = counts_;
    if (per_bin_.extent(0)) {
      auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), per_bin_);
      for (int b = 0; b <= kMaxBin; ++b) c.per_bin[b] = h(b);
    }
    return c;
  }
  const ActiveSet<Space>& active() const { return active_; }

  // A new block at time t, every particle synchronised there: bins from each
  // particle's criteria, capped at twice its last step. comm: the ranks that
  // share the block (its length from every rank's steps).
  void start_block(const ParticleSet<Dim, Space>& ps, const PhysicsOptions& opt, double t, double left,
                   const Comm* comm = nullptr) {
    const int n = static_cast<int>(ps.size());
    allocate(n);
    const auto crit = StepCriteria<Dim, Space>::from(ps, opt);
    const auto last = ps.scalar(Scalar::TimeStep);
    const auto bin = ps.scalar(Scalar::TimeBin);
    double lo = 0.0, hi = 0.0;
    Kokkos::parallel_reduce(
        "ksph::bins::criteria", Kokkos::RangePolicy<Space>(0, n),
        KOKKOS_LAMBDA(int i, double& mn, double& mx) {
          const double d = capped_step(crit, i, static_cast<double>(last(i)));
          mn = math::min(mn, d);
          mx = math::max(mx, d);
        },
        Kokkos::Min<double>(lo), Kokkos::Max<double>(hi));
    if (comm) lo = comm->min(lo), hi = comm->max(hi);
    if (!(lo > 0.0) || !std::isfinite(lo))
      throw std::runtime_error("time step " + std::to_string(lo) + " at t = " + std::to_string(t) +
                               " is not a positive finite number: the run has become unstable");
    const double block = block_length(lo, hi, left);
    int deepest = 0;
    Kokkos::parallel_reduce(
        "ksph::bins::start", Kokkos::RangePolicy<Space>(0, n),
        KOKKOS_LAMBDA(int i, int& m) {
          const int b = bin_for_step(block, capped_step(crit, i, static_cast<double>(last(i))));
          bin(i) = static_cast<Real>(b);
          m = math::max(m, b);
        },
        Kokkos::Max<int>(deepest));
    if (deepest > kMaxBin)
      throw std::runtime_error("a particle's step is below 2^-40 of the block: unstable");
    t0_ = t, length_ = block, now_ = 0;
    ++counts_.blocks;
  }

  // The tick where the shortest step ends (comm: on every rank).
  Tick next_tick(const ParticleSet<Dim, Space>& ps, const Comm* comm = nullptr) const {
    const auto bin = ps.scalar(Scalar::TimeBin);
    int deepest = 0;
    Kokkos::parallel_reduce(
        "ksph::bins::deepest", Kokkos::RangePolicy<Space>(0, ps.size()),
        KOKKOS_LAMBDA(int i, int& m) { m = math::max(m, static_cast<int>(bin(i))); },
        Kokkos::Max<int>(deepest));
    if (comm) deepest = static_cast<int>(comm->max(static_cast<double>(deepest)));
    const Tick T = bin_ticks(deepest);
    return (now_ / T + 1) * T;
  }

  // due(i): particle i's step ends at tick `next` (a device functor).
  struct DueAt {
    ScalarView<Space> bin;
    Tick next;
    KOKKOS_INLINE_FUNCTION bool operator()(int i) const { return ends_step(next, static_cast<int>(bin(i))); }
  };
  DueAt due_at(const ParticleSet<Dim, Space>& ps, Tick next) const {
    return {ps.scalar(Scalar::TimeBin), next};
  }

  // The particles that end a step at tick `next`: the due ones and, with the
  // limiter (gap > 0), their neighbours woken from steps more than 2^gap times
  // longer (gap 0: no limiter). Particles must be in
  // cell order. Several ranks: `own` flags this rank's particles (ghosts are
  // woken but not active themselves); whether the limiter runs is decided
  // over every rank; a repeated selection (own.count_it false) is not counted.
  struct Ownership {
    IndexView<Space> flag;  // empty: every particle is this rank's
    int count = 0;          // this rank's particles
    const Comm* comm = nullptr;
    bool count_it = true;
    // Given: due ghosts do not walk; the owners of the due ones walk them, and
    // this hands each ghost's wake level (per slot) to its owner, who keeps the
    // largest (Distribution::return_max).
    std::function<void(const IndexView<Space>&)> return_wakes;
  };
  const ActiveSet<Space>& select_active(const ParticleSet<Dim, Space>& ps, const CellList<Dim, Space>& cells,
                                        double kernel_radius, Tick next, int gap,
                                        const Ownership& own = Ownership{}) {
    const IndexView<Space> owned = own.flag;
    const int n = static_cast<int>(ps.size());
    allocate(n);
    const auto bin = ps.scalar(Scalar::TimeBin);
    const auto wake = wake_;
    const auto list = list_;
    Kokkos::parallel_for(
        "ksph::bins::reset", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) { wake(i) = -1; });
    int due = 0;
    const DueAt is_due = due_at(ps, next);
    Kokkos::parallel_scan(
        "ksph::bins::due", Kokkos::RangePolicy<Space>(0, n),
        KOKKOS_LAMBDA(int i, int& sum, bool final) {
          if (!is_due(i)) return;
          if (final) list(sum) = i;
          ++sum;
        },
        due);
    int count = due, due_here = due;
    if (owned.extent(0)) {  // this rank's due particles, then (below) its due and woken ones
      Kokkos::parallel_reduce(
          "ksph::bins::due_owned", Kokkos::RangePolicy<Space>(0, due),
          KOKKOS_LAMBDA(int k, int& c) { c += owned(list(k)); }, due_here);
    }
    // the limiter runs unless every particle (of every rank) is due
    const bool wakes = gap > 0 && (own.comm ? own.comm->any(due_here < own.count) : due < n);
    if (wakes) {
      wake_neighbours(ps, cells, kernel_radius, due, gap, own.return_wakes ? owned : IndexView<Space>());
      if (own.return_wakes) own.return_wakes(wake_);
    }
    if (wakes || owned.extent(0)) {
      Kokkos::parallel_scan(
          "ksph::bins::active", Kokkos::RangePolicy<Space>(0, n),
          KOKKOS_LAMBDA(int i, int& sum, bool final) {
            const int b = static_cast<int>(bin(i));
            if (!ends_step(next, b) && (!wakes || wake(i) <= b)) return;
            if (owned.extent(0) && !owned(i)) return;
            if (final) list(sum) = i;
            ++sum;
          },
          count);
    }
    active_.list = count == n && !owned.extent(0) ? IndexView<Space>() : list_;
    active_.count = count;
    if (own.count_it) {
      counts_.updates += count;
      counts_.woken += count - due_here;
      ++counts_.substeps;
    }
    return active_;
  }

  // Every neighbour j of a due particle i (r < R h_i: i's own support, so no
  // reach map is needed) must take a bin >= bin_i - gap: wake(j) holds the
  // largest such bound (an integer max, so the result does not depend on the
  // order of the atomics). A j that reaches i only with its own larger support
  // is woken a substep later, when the front is within i's support.
  // walkers: where given, only the due particles flagged in it walk.
  void wake_neighbours(const ParticleSet<Dim, Space>& ps, const CellList<Dim, Space>& cells,
                       double kernel_radius, int due, int gap, const IndexView<Space>& walkers) {
    const CellGrid<Dim> g = cells.grid();
    const auto offsets = cells.offsets();
    const auto x = ps.position();
    const auto h = ps.scalar(Scalar::SmoothingLength);
    const auto bin = ps.scalar(Scalar::TimeBin);
    const auto wake = wake_;
    const auto list = list_;
    const double R = kernel_radius;
    // the smallest bin of each chunk of kChunk slots: a window whose chunks all
    // hold bins >= bin_i - gap has no one to wake (most windows, away from a front)
    const auto chunk_min = chunk_min_;
    const int n = static_cast<int>(ps.size());
    Kokkos::parallel_for(
        "ksph::bins::chunk_min", Kokkos::RangePolicy<Space>(0, (n + kChunk - 1) / kChunk),
        KOKKOS_LAMBDA(int c) {
          int m = kMaxBin + 1;
          for (int j = c * kChunk; j < math::min(n, (c + 1) * kChunk); ++j)
            m = math::min(m, static_cast<int>(bin(j)));
          chunk_min(c) = m;
        });
    Kokkos::parallel_for(
        "ksph::bins::wake", Kokkos::RangePolicy<Space>(0, due), KOKKOS_LAMBDA(int k) {
          const int i = list(k);
          const int level = static_cast<int>(bin(i)) - gap;
          if (level <= 0 || (walkers.extent(0) && !walkers(i))) return;
          double xi[Dim];
          for (int d = 0; d < Dim; ++d) xi[d] = x(i, d);
          const double radius = R * static_cast<double>(h(i));
          for_each_window(g, offsets, xi, radius, [&](const Window<Dim>& w) {
            if (w.end <= w.begin) return;
            int lowest = kMaxBin + 1;
            for (int c = w.begin / kChunk; c <= (w.end - 1) / kChunk; ++c)
              lowest = math::min(lowest, chunk_min(c));
            if (lowest >= level) return;
            for (int j = w.begin; j < w.end; ++j) {
              if (static_cast<int>(bin(j)) >= level) continue;
              double r2 = 0.0;
              for (int d = 0; d < Dim; ++d) {
                const double dx = w.shift[d] + w.sign[d] * x(j, d);  // x_i - x_j' (neighbors/windows.hpp)
                r2 += dx * dx;
              }
              if (r2 < radius * radius && wake(j) < level) Kokkos::atomic_fetch_max(&wake(j), level);
            }
          });
        });
  }

  // After the active particles' closing kick: record the step each took and
  // pick its next bin. Throws when a step falls below the deepest bin.
  void assign_bins(const ParticleSet<Dim, Space>& ps, const PhysicsOptions& opt, Tick next, bool limiter) {
    const auto crit = StepCriteria<Dim, Space>::from(ps, opt);
    const auto last = ps.scalar(Scalar::TimeStep);
    const auto bin = ps.scalar(Scalar::TimeBin);
    const auto wake = wake_;
    const auto act = active_;
    const auto per_bin = per_bin_;
    const double block = length_;
    const StepTaken step_of = step_taken(ps, next);
    const int floor_bin = aligned_bin(next);
    int too_short = 0;
    Kokkos::parallel_reduce(
        "ksph::bins::assign", Kokkos::RangePolicy<Space>(0, act.count),
        KOKKOS_LAMBDA(int k, int& bad) {
          const int i = act(k);
          const double taken = step_of(i);
          Kokkos::atomic_add(&per_bin(static_cast<int>(bin(i))), 1L);
          int b = math::max(bin_for_step(block, capped_step(crit, i, taken)), floor_bin);
          if (limiter) b = math::max(b, wake(i));
          last(i) = static_cast<Real>(taken);
          bin(i) = static_cast<Real>(b);
          bad += b > kMaxBin;
        },
        too_short);
    if (too_short > 0)
      throw std::runtime_error(
          std::to_string(too_short) +
          " particles need a step below 2^-40 of the block: the run has become unstable");
    now_ = next;
  }

  // The length of each active particle's step ending at `next` (its closing kick).
  struct StepTaken {
    ScalarView<Space> bin;
    Tick next;
    double tick;
    KOKKOS_INLINE_FUNCTION double operator()(int i) const {
      return tick * static_cast<double>(next - step_start(next, static_cast<int>(bin(i))));
    }
  };
  StepTaken step_taken(const ParticleSet<Dim, Space>& ps, Tick next) const {
    return {ps.scalar(Scalar::TimeBin), next, std::ldexp(length_, -kMaxBin)};
  }

  void allocate(int n) {
    if (static_cast<int>(wake_.extent(0)) >= n) return;
    wake_ = IndexView<Space>("ksph::bins::wake", n);
    list_ = IndexView<Space>("ksph::bins::active", n);
    chunk_min_ = IndexView<Space>("ksph::bins::chunk_min", n / kChunk + 1);
    if (per_bin_.extent(0) == 0)
      per_bin_ = Kokkos::View<long*, typename Space::memory_space>("ksph::bins::per_bin", kMaxBin + 1);
  }
  std::size_t bytes_per_particle() const { return 2 * sizeof(int); }  // + one int per chunk

 private:
  double t0_ = 0.0, length_ = 0.0;
  Tick now_ = 0;
  static constexpr int kChunk = 32;
  IndexView<Space> wake_, list_, chunk_min_;
  Kokkos::View<long*, typename Space::memory_space> per_bin_;
  ActiveSet<Space> active_;
  StepCounts counts_;
};

}  // namespace ksph
