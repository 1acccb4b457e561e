#pragma once
// A rank's share of a distributed run: its owned particles (those in its
// domain cells, parallel/domain_map.hpp) and, while forces are evaluated,
// ghost copies of the other ranks' particles within the halo width.
//
//   keep_owned   from a full set that every rank holds (the start)
//   migrate      after a drift: particles whose domain cell belongs to
//                another rank move there with every attribute
//   rebalance    a new cut when one rank holds too much of the work
//   add_ghosts   ghosts beside the owned particles (whole records): each
//                particle within the halo width of another rank's cells
//                (picked on the device); those that sort before the owned
//                ones go in front of them
//   locate       after the cell list reordered the particles: where the
//                owned particles, the sent ones and the ghosts now sit
//   refresh      the ghosts take their owners' new values of some fields
//   return_max   the other way: the owners keep the largest of their ghosts'
//                values (the limiter's wake levels)
//   drop_ghosts  back to the owned particles
//
// Messages are rows of doubles (parallel/comm.hpp); rows keep the
// sender's slot order, so what arrives never depends on timing.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "neighbors/cell_grid.hpp"
#include "neighbors/pair_contract.hpp"
#include "parallel/comm.hpp"
#include "parallel/domain_map.hpp"
#include "parallel/particle_records.hpp"

namespace ksph {

namespace detail {
// The domain cell of particles 0..count-1.
template <int Dim, class Space>
IndexView<Space> domain_cells(const CoordView<Dim, Space>& x, int count, const DomainGrid<Dim>& g) {
  IndexView<Space> c(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::dist::cell"), std::max(1, count));
  Kokkos::parallel_for(
      "ksph::dist::domain_cell", Kokkos::RangePolicy<Space>(0, count), KOKKOS_LAMBDA(int k) {
        double p[Dim];
        for (int d = 0; d < Dim; ++d) p[d] = x(k, d);
        c(k) = g.cell(p);
      });
  return c;
}
// The same on the host.
template <int Dim, class Space>
std::vector<int> host_domain_cells(const CoordView<Dim, Space>& x, int count, const DomainGrid<Dim>& g) {
  auto hc = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), domain_cells<Dim, Space>(x, count, g));
  return std::vector<int>(hc.data(), hc.data() + count);
}
// v holds at least n entries, kept between calls (a fresh View per gathering
// costs page faults); a new one has room for a quarter more, as the counts
// change a little every gathering.
template <class V>
void grow(V& v, std::size_t n, const char* name) {
  n = std::max<std::size_t>(1, n);
  if (v.extent(0) < n) v = V(Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string(name)), n + n / 4);
}
// The particles 0..n-1 whose domain cell another rank than me owns (owner:
// per domain cell), ascending, with those ranks, to the host: after a drift
// few leave, so only they cross. A pass puts each one's owner in rank_of, a
// scan lists the leavers and their ranks in pairs (a scan may call its body
// twice). rank_of, pairs: grown as needed.
template <int Dim, class Space>
void find_leavers(const CoordView<Dim, Space>& x, int n, const DomainGrid<Dim>& g,
                  const IndexView<Space>& owner, int me, IndexView<Space>& rank_of, IndexView<Space>& pairs,
                  std::vector<int>& leave, std::vector<int>& to) {
  grow(rank_of, n, "ksph::dist::owner");
  grow(pairs, 2 * n, "ksph::dist::leavers");
  const auto where = rank_of, list = pairs;
  Kokkos::parallel_for(
      "ksph::dist::owner", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
        double p[Dim];
        for (int d = 0; d < Dim; ++d) p[d] = x(i, d);
        where(i) = owner(g.cell(p));
      });
  int count = 0;
  Kokkos::parallel_scan(
      "ksph::dist::leavers", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, int& k, bool final) {
        if (where(i) == me) return;
        if (final) list(2 * k) = i, list(2 * k + 1) = where(i);
        ++k;
      },
      count);
  const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                     Kokkos::subview(pairs, Kokkos::make_pair(0, 2 * count)));
  leave.resize(count);
  to.resize(count);
  for (int k = 0; k < count; ++k) leave[k] = h(2 * k), to[k] = h(2 * k + 1);
}
// Particles (weights empty) or their weights per domain cell.
inline std::vector<double> cell_weights(const std::vector<int>& cells, const std::vector<double>& weights,
                                        int domain_cells) {
  std::vector<double> w(domain_cells, 0.0);
  for (std::size_t i = 0; i < cells.size(); ++i) w[cells[i]] += weights.empty() ? 1.0 : weights[i];
  return w;
}
// A host vector into a device View, in the View's own memory where it is large enough (grow()).
template <class V, class T>
void fill(V& v, const std::vector<T>& values, const char* name) {
  grow(v, values.size(), name);
  auto h = Kokkos::create_mirror_view(v);
  for (std::size_t k = 0; k < values.size(); ++k) h(k) = values[k];
  Kokkos::deep_copy(v, h);
}
template <class Space>
IndexView<Space> to_device(const std::vector<int>& v, const char* name) {
  IndexView<Space> d;
  fill(d, v, name);
  return d;
}
template <class Space>
void map_through(const IndexView<Space>& where, const IndexView<Space>& in, int first, int count,
                 const IndexView<Space>& out) {
  const bool listed = in.extent(0) > 0;
  Kokkos::parallel_for(
      "ksph::dist::map", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { out(k) = where(first + (listed ? in(k) : k)); });
}
// After a reorder (perm(s): the particle slot s held before; slots front ..
// front + n_own - 1 were owned), in one scan: where(i), the slot particle i went
// to; flag(s), 1 for an owned particle; before(s), the owned ones in slots
// 0..s-1 (n + 1 entries); order, the owned slots ascending, then the ghosts' ascending.
template <class Space>
void locate_slots(const IndexView<Space>& perm, int n, int front, int n_own, const IndexView<Space>& where,
                  const IndexView<Space>& flag, const IndexView<Space>& before,
                  const IndexView<Space>& order) {
  Kokkos::parallel_scan(
      "ksph::dist::locate", Kokkos::RangePolicy<Space>(0, n + 1),
      KOKKOS_LAMBDA(int s, int& owned, bool final) {
        const bool own = s < n && perm(s) >= front && perm(s) < front + n_own;
        if (final) {
          before(s) = owned;
          if (s < n) {
            where(perm(s)) = s;
            flag(s) = own ? 1 : 0;
            order(own ? owned : n_own + (s - owned)) = s;
          }
        }
        owned += own ? 1 : 0;
      });
}
// Positions and reach of the particles i < n with due(i), as rows (x, reach) on the host.
template <int Dim, class Space, class Due, class Reach>
std::vector<double> host_due_points(const CoordView<Dim, Space>& x, int n, const Due& due,
                                    const Reach& reach) {
  int count = 0;
  Kokkos::parallel_reduce(
      "ksph::dist::due_count", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, int& c) { c += due(i); }, count);
  Kokkos::View<double**, Kokkos::LayoutRight, typename Space::memory_space> rows(
      Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::dist::due"), std::max(1, count), Dim + 1);
  Kokkos::parallel_scan(
      "ksph::dist::due_points", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i, int& k, bool final) {
        if (!due(i)) return;
        if (final) {
          for (int d = 0; d < Dim; ++d) rows(k, d) = x(i, d);
          rows(k, Dim) = reach(i);
        }
        ++k;
      });
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows);
  return std::vector<double>(h.data(), h.data() + static_cast<std::size_t>(count) * (Dim + 1));
}
// Whether record row k sorts before (cell, id) = pivot in a bin on g (cells, then ids).
template <int Dim, class Space>
struct SortsBefore {
  RecordBuffer<Space> rows;
  CellGrid<Dim> g;
  int cell;
  ParticleId id;
  KOKKOS_INLINE_FUNCTION bool operator()(int k) const {
    double p[Dim];
    for (int d = 0; d < Dim; ++d) p[d] = rows(k, 1 + d);
    const int c = g.cell_of(p);
    return c < cell || (c == cell && bits_id(rows(k, 0)) < id);
  }
};
// The halo lists (HaloLists) in device memory, for the kernel that picks the
// ghosts; each target by its rank's slot among the ranks near this one (only
// Views: kernels capture it).
template <int Dim, class Space>
struct DeviceHalo {
  static constexpr int slots_per_pass = 32;  // bits of a flag word
  IndexView<Space> offsets, slot, first, last, box_cells;
  Kokkos::View<double*, typename Space::memory_space> boxes, widths;
  Kokkos::View<double*, typename Space::memory_space> reach;  // per target: its boxes' widened bounds

  // Copies h in, into the Views of the last copy where they are large enough;
  // returns the ranks near this one, ascending (slot s is rank [s]).
  std::vector<int> upload(const HaloLists<Dim>& h) {
    std::vector<int> ranks;
    for (const auto& t : h.targets) ranks.push_back(t.rank);
    std::sort(ranks.begin(), ranks.end());
    ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
    std::vector<int> s, f, l;
    std::vector<double> bounds;  // lo[Dim], hi[Dim] per target
    for (const auto& t : h.targets) {
      s.push_back(static_cast<int>(std::lower_bound(ranks.begin(), ranks.end(), t.rank) - ranks.begin()));
      f.push_back(t.first), l.push_back(t.last);
      double lo[Dim], hi[Dim];
      for (int d = 0; d < Dim; ++d) lo[d] = HUGE_VAL, hi[d] = -HUGE_VAL;
      for (int b = t.first; b < t.last; ++b) {
        const double* box = &h.boxes[2 * Dim * b];
        const double width = h.widths[h.box_cells[b]];
        for (int d = 0; d < Dim; ++d)
          lo[d] = std::min(lo[d], box[d] - width), hi[d] = std::max(hi[d], box[Dim + d] + width);
      }
      bounds.insert(bounds.end(), lo, lo + Dim);
      bounds.insert(bounds.end(), hi, hi + Dim);
    }
    fill(offsets, h.offsets, "ksph::dist::halo_offsets");
    fill(slot, s, "ksph::dist::halo_slot");
    fill(first, f, "ksph::dist::halo_first");
    fill(last, l, "ksph::dist::halo_last");
    fill(box_cells, h.box_cells, "ksph::dist::halo_box_cells");
    fill(boxes, h.boxes, "ksph::dist::halo_boxes");
    fill(widths, h.widths, "ksph::dist::halo_widths");
    fill(reach, bounds, "ksph::dist::halo_reach");
    return ranks;
  }
  // Bit s - base set: x (in domain cell c) is within the halo of slot s
  // (HaloLists::within), for the slots base .. base + slots_per_pass - 1.
  KOKKOS_INLINE_FUNCTION unsigned near(int c, int base, const double (&x)[Dim]) const {
    unsigned bits = 0;
    for (int k = offsets(c); k < offsets(c + 1); ++k) {
      const int s = slot(k) - base;
      if (s < 0 || s >= slots_per_pass) continue;
      if (!near_box<Dim>(&reach(2 * Dim * k), 0.0, x)) continue;  // outside every box: most particles
      for (int b = first(k); b < last(k); ++b)
        if (near_box<Dim>(&boxes(2 * Dim * b), widths(box_cells(b)), x)) {
          bits |= 1u << s;
          break;
        }
    }
    return bits;
  }
};
template <class Space>
using FlagView = Kokkos::View<unsigned*, typename Space::memory_space>;
// Lists in `out` (grown as needed) the owned particles 0..n-1 (domain cell
// cell(i)) within the halo of each rank near this one: in rank order, ascending
// within a rank (ranks: the slots' ranks, as upload() gave them); rows[r]: how
// many for rank r; returns how many in all. One halo test per particle (per
// 32 nearby ranks) into flag bits, then per rank a scan over the flags: a scan
// may call its body twice.
template <int Dim, class Space>
int pick_ghosts(const DeviceHalo<Dim, Space>& halo, const std::vector<int>& ranks,
                const CoordView<Dim, Space>& x, const IndexView<Space>& cell, int n, FlagView<Space>& flags,
                IndexView<Space>& out, std::vector<long>& rows) {
  grow(flags, n, "ksph::dist::near_flags");
  const auto bits = flags;
  const int n_slots = static_cast<int>(ranks.size());
  int total = 0;
  for (int base = 0; base < n_slots; base += halo.slots_per_pass) {
    Kokkos::parallel_for(
        "ksph::dist::near_ranks", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
          double p[Dim];
          for (int d = 0; d < Dim; ++d) p[d] = x(i, d);
          bits(i) = halo.near(cell(i), base, p);
        });
    for (int s = base; s < std::min(n_slots, base + halo.slots_per_pass); ++s) {
      const int need = total + std::max(1, n);  // at most every particle per rank
      if (!out.data())
        out = IndexView<Space>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "ksph::dist::send"),
                               need + n / 4);
      else if (static_cast<int>(out.extent(0)) < need)
        Kokkos::resize(out, need + n / 4);
      const auto dest = out;
      const unsigned bit = 1u << (s - base);
      const int at = total;
      int count = 0;
      Kokkos::parallel_scan(
          "ksph::dist::pick_ghosts", Kokkos::RangePolicy<Space>(0, n),
          KOKKOS_LAMBDA(int i, int& k, bool final) {
            if (!(bits(i) & bit)) return;
            if (final) dest(at + k) = i;
            ++k;
          },
          count);
      rows[ranks[s]] = count;
      total += count;
    }
  }
  return total;
}
// Slot i's (cell, id) in a bin on g (key: room for the two).
template <class Space>
using SortKeyView = Kokkos::View<long[2], typename Space::memory_space>;
template <int Dim, class Space>
std::pair<int, ParticleId> sort_key(const CoordView<Dim, Space>& x, const IdView<Space>& ids, int i,
                                    const CellGrid<Dim>& g, const SortKeyView<Space>& key) {
  Kokkos::parallel_for(
      "ksph::dist::key", Kokkos::RangePolicy<Space>(0, 1), KOKKOS_LAMBDA(int) {
        double p[Dim];
        for (int d = 0; d < Dim; ++d) p[d] = x(i, d);
        key(0) = g.cell_of(p);
        key(1) = static_cast<long>(ids(i));
      });
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), key);
  return {static_cast<int>(h(0)), static_cast<ParticleId>(h(1))};
}
// Slots for count arriving rows: in front (0.., in arrival order) those that
// sort before the pivot, the others after the n_own owned slots. Returns how
// many go in front. (The rows are read once, into ahead; the scan and the back
// rows' slots, which wait for the count, read only that.)
template <int Dim, class Space>
int place_rows(const SortsBefore<Dim, Space>& before, int count, int n_own, const IndexView<Space>& ahead,
               const IndexView<Space>& dest) {
  Kokkos::parallel_for(
      "ksph::dist::sorts_before", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k) { ahead(k) = before(k) ? 1 : 0; });
  int front = 0;
  Kokkos::parallel_scan(
      "ksph::dist::place", Kokkos::RangePolicy<Space>(0, count),
      KOKKOS_LAMBDA(int k, int& f, bool final) {
        if (final) dest(k) = ahead(k) ? f : -1 - (k - f);
        f += ahead(k);
      },
      front);
  const int back = front + n_own;
  Kokkos::parallel_for(
      "ksph::dist::place_back", Kokkos::RangePolicy<Space>(0, count), KOKKOS_LAMBDA(int k) {
        if (dest(k) < 0) dest(k) = back - 1 - dest(k);
      });
  return front;
}
}  // namespace detail

// Where particles may be active at a substep of individual steps: domain cells
// of every rank (flags), and how many halo widths around them the particles'
// own neighbourhoods must be whole as well (1 where a pass reads a quantity
// that an inactive neighbour computes from its neighbours: IAD matrices).
struct ActiveRegion {
  std::vector<char> cells;
  int rings = 0;
};

template <int Dim, class Space>
class Distribution {
 public:
  using Particles = ParticleSet<Dim, Space>;
  using Records = ParticleRecords<Dim, Space>;

  Distribution(const Comm& comm, const Box<Dim>& box) : comm_(comm), map_(box, comm.size()) {}

  const Comm& comm() const { return comm_; }
  const DomainMap<Dim, Space>& map() const { return map_; }
  int owned_count() const { return n_own_; }
  long global_count(const Particles& ps) const {
    return comm_.sum(static_cast<long>(has_ghosts_ ? n_own_ : static_cast<int>(ps.size())));
  }
  // The owned particles as an active set (after locate(); all of them before add_ghosts).
  ActiveSet<Space> owned() const {
    if (!has_ghosts_) return ActiveSet<Space>::all(n_own_);
    ActiveSet<Space> a;
    a.list = owned_slots_;
    a.count = n_own_;
    return a;
  }

  // Every rank holds the same particles: cut by their count, keep one's own.
  void keep_owned(Particles& ps) {
    const int n = static_cast<int>(ps.size());
    const auto hc = cells_of(ps, n);
    map_.cut(detail::cell_weights(hc, {}, map_.cells()));
    std::vector<int> leave;
    for (int i = 0; i < n; ++i)
      if (map_.owners()[hc[i]] != comm_.rank()) leave.push_back(i);
    compact(ps, leave);
    n_own_ = static_cast<int>(ps.size());
  }

  // After a drift: particles that left this rank's cells go to their new owners.
  void migrate(Particles& ps) {
    const int n = static_cast<int>(ps.size());
    std::vector<int> leave, to;
    detail::find_leavers<Dim, Space>(ps.position(), n, map_.grid(), map_.owner_view(), comm_.rank(),
                                     owner_of_, leavers_, leave, to);
    // in rank order, ascending within a rank
    std::vector<long> rows_to(comm_.size(), 0), at(comm_.size(), 0);
    for (int r : to) ++rows_to[r];
    for (int r = 1; r < comm_.size(); ++r) at[r] = at[r - 1] + rows_to[r - 1];
    std::vector<int> send(leave.size());
    for (std::size_t k = 0; k < leave.size(); ++k) send[at[to[k]]++] = leave[k];
    RecordBuffer<Space> arrived;
    const int got = exchange(ps, detail::to_device<Space>(send, "ksph::dist::pack"),
                             static_cast<int>(send.size()), rows_to, arrived, migrated_rows_);
    compact(ps, leave);
    const int kept = static_cast<int>(ps.size());
    ps.resize(kept + got);
    if (got) Records::unpack(ps, arrived, kept, got);
    n_own_ = static_cast<int>(ps.size());
    migrated_ += static_cast<long>(send.size());
  }

  // Cuts the curve again when the most loaded rank holds more than `threshold`
  // times the mean work (work(i): particle i's, parallel/work_model.hpp), and
  // moves the particles to their new owners. Called where every particle sits
  // in its owner's cells (after migrate or keep_owned), so a rank's load is the
  // sum over its own particles: two numbers per rank on the way, the per-cell
  // weights only for a re-cut. An empty `work`: one unit per particle (global steps).
  // (Ownership never changes the particles' values, so a re-cut changes no result.)
  bool rebalance(Particles& ps, double threshold, const Kokkos::View<double*, Space>& work) {
    const int n = static_cast<int>(ps.size());
    const bool counted = work.extent(0) == 0;
    double mine = n;
    if (!counted)
      Kokkos::parallel_reduce(
          "ksph::dist::work", Kokkos::RangePolicy<Space>(0, n),
          KOKKOS_LAMBDA(int i, double& s) { s += work(i); }, mine);
    const double total = comm_.sum(mine), most = comm_.max(mine), mean = total / comm_.size();
    imbalance_ = mean > 0.0 ? most / mean : 1.0;
    if (total == 0.0 || most <= threshold * mean) return false;
    std::vector<double> per_particle;
    if (!counted) {
      auto hw = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), work);
      per_particle.assign(hw.data(), hw.data() + n);
    }
    std::vector<double> weights = detail::cell_weights(cells_of(ps, n), per_particle, map_.cells());
    comm_.sum(weights);
    map_.cut(weights);
    const auto load = map_.loads(weights);
    imbalance_ = *std::max_element(load.begin(), load.end()) / mean;
    migrate(ps);
    ++recuts_;
    return true;
  }
  // The most loaded rank's work over the mean, at the last check (after its re-cut, if any).
  double imbalance() const { return imbalance_; }
  long recuts() const { return recuts_; }

  // Under individual steps, before add_ghosts: the cells within reach(i) (per
  // axis) of a due owned particle i (due(i), reach(i): device functors), over
  // every rank. The limiter wakes the neighbours within a due particle's
  // support, so every particle active at the substep lies in these cells.
  template <class Due, class Reach>
  ActiveRegion active_region(const Particles& ps, const Due& due, const Reach& reach) const {
    const auto rows =
        detail::host_due_points<Dim, Space>(ps.position(), static_cast<int>(ps.size()), due, reach);
    std::vector<char> mine(map_.cells(), 0);
    for (std::size_t k = 0; k < rows.size(); k += Dim + 1) {
      double x[Dim];
      for (int d = 0; d < Dim; ++d) x[d] = rows[k + d];
      map_.mark_near(mine, x, rows[k + Dim]);
    }
    std::vector<long> any(mine.begin(), mine.end());
    comm_.sum(any);
    ActiveRegion region;
    region.cells.resize(any.size());
    for (std::size_t c = 0; c < any.size(); ++c) region.cells[c] = any[c] > 0;
    return region;
  }

  // Per domain cell, over every rank: the largest support(i) (a device functor)
  // of the particles of `of` (owned ones) in it. With cells: also each one's
  // domain cell, in the order of `of` (for the next add_ghosts; valid until the
  // next call asking for them). One pass for both.
  template <class Support>
  std::vector<double> largest_support(const Particles& ps, const ActiveSet<Space>& of, const Support& support,
                                      IndexView<Space>* cells = nullptr) const {
    if (static_cast<int>(support_most_.extent(0)) != map_.cells())
      support_most_ = Kokkos::View<double*, Space>("ksph::dist::support", map_.cells());
    else
      Kokkos::deep_copy(support_most_, 0.0);
    const auto most = support_most_;
    if (cells) detail::grow(support_cells_, of.count, "ksph::dist::cell");
    const IndexView<Space> c = cells ? support_cells_ : IndexView<Space>();
    const auto x = ps.position();
    const auto g = map_.grid();
    Kokkos::parallel_for(
        "ksph::dist::cell_support", Kokkos::RangePolicy<Space>(0, of.count), KOKKOS_LAMBDA(int k) {
          const int i = of(k);
          double p[Dim];
          for (int d = 0; d < Dim; ++d) p[d] = x(i, d);
          const int cell = g.cell(p);
          if (c.extent(0)) c(k) = cell;
          const double s = support(i);
          auto& m = most(cell);
          if (s > m) Kokkos::atomic_fetch_max(&m, s);  // max: the same whatever the order
        });
    if (cells) *cells = c;
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), most);
    std::vector<double> per_cell(h.data(), h.data() + map_.cells());
    comm_.max(per_cell);
    return per_cell;
  }

  // Ghosts: every owned particle within widths[c] (per axis) of another rank's
  // domain cell c goes there. They arrive after the owned ones or, with the
  // grid the next bin sorts on (order), those that sort before the owned
  // particles' middle one in front of them: the bin then moves only the owned
  // particles among ghosts, not the whole block behind them. With a region,
  // only of the region's cells (and `rings` largest widths around them): the other
  // cells hold no active particle, and what their particles compute is not used.
  // sent: the attributes a ghost carries (null: all; the others arrive NaN);
  // cells: the owned particles' domain cells as largest_support() gave them, if no
  // particle moved since (null: found here).
  void add_ghosts(Particles& ps, const std::vector<double>& widths, const ActiveRegion* region = nullptr,
                  const FieldSet* sent = nullptr, const IndexView<Space>* cells = nullptr,
                  const CellGrid<Dim>* order = nullptr) {
    n_own_ = static_cast<int>(ps.size());
    map_.set_halo_widths(widths, comm_.rank());
    HaloLists<Dim> narrow;
    if (region) {
      const double width = map_.halo().width;
      narrow = map_.halo().narrowed(region->rings ? map_.dilated(region->cells, region->rings * width)
                                                  : region->cells);
      halo_boxes_left_out_ += static_cast<long>(map_.halo().box_cells.size() - narrow.box_cells.size());
    }
    const HaloLists<Dim>& halo = region ? narrow : map_.halo();
    const IndexView<Space> cell =
        cells ? *cells : detail::domain_cells<Dim, Space>(ps.position(), n_own_, map_.grid());
    // the owned particles in each nearby rank's halo, picked on the device (in rank
    // order, ascending within each): packed here, refreshed later
    const std::vector<int> near = device_halo_.upload(halo);
    rows_to_.assign(comm_.size(), 0);
    n_send_ = detail::pick_ghosts<Dim, Space>(device_halo_, near, ps.position(), cell, n_own_, near_flags_,
                                              send_idx_, rows_to_);
    RecordBuffer<Space> arrived;
    n_ghost_ = exchange(ps, send_idx_, n_send_, rows_to_, arrived, rows_from_, sent);
    n_front_ = 0;
    if (order && n_ghost_ > 0 && n_own_ > 0) {
      const auto pivot = detail::sort_key<Dim, Space>(ps.position(), ps.ids(), n_own_ / 2, *order, key_);
      detail::grow(ghost_dest_, n_ghost_, "ksph::dist::ghost_dest");
      detail::grow(ghost_ahead_, n_ghost_, "ksph::dist::ghost_ahead");
      n_front_ = detail::place_rows<Dim, Space>({arrived, *order, pivot.first, pivot.second}, n_ghost_,
                                                n_own_, ghost_ahead_, ghost_dest_);
    }
    ps.push_front(n_front_);
    ps.resize(n_own_ + n_ghost_);
    if (n_ghost_)
      Records::unpack(ps, arrived, n_own_, n_ghost_, sent, n_front_ ? ghost_dest_ : IndexView<Space>());
    has_ghosts_ = true;
    located_ = false;
    ghost_rows_ += n_ghost_;
    ++ghost_sets_;
  }

  // After ParticleSet::reorder(perm) (perm(s): the index slot s held before).
  void locate(const IndexView<Space>& perm) {
    const int n = n_own_ + n_ghost_;
    detail::grow(where_, n, "ksph::dist::where");
    detail::grow(owned_slots_, n, "ksph::dist::owned");
    detail::grow(send_slots_, n_send_, "ksph::dist::send_slots");
    detail::grow(ghost_slots_, n_ghost_, "ksph::dist::ghost_slots");
    detail::grow(owned_flag_, n, "ksph::dist::owned_flag");
    detail::grow(owned_before_, n + 1, "ksph::dist::owned_before");
    detail::locate_slots<Space>(perm, n, n_front_, n_own_, where_, owned_flag_, owned_before_, owned_slots_);
    detail::map_through<Space>(where_, send_idx_, n_front_, n_send_, send_slots_);
    if (n_front_)
      detail::map_through<Space>(where_, ghost_dest_, 0, n_ghost_, ghost_slots_);
    else
      detail::map_through<Space>(where_, IndexView<Space>(), n_own_, n_ghost_, ghost_slots_);
    located_ = true;
  }
  // slot -> 1 where this rank owns the particle, 0 for a ghost (after locate()).
  const IndexView<Space>& owned_flags() const { return owned_flag_; }
  // slot s -> the owned particles in slots 0..s-1 (n + 1 entries, after locate()).
  const IndexView<Space>& owned_before() const { return owned_before_; }

  // The ghosts take their owners' values of these columns (each a particle's
  // value at its slot, contiguous, after locate()), all in one message, up to
  // kFusedColumns per kernel (whole rows of the message at once).
  template <class T>
  void refresh(const std::vector<T*>& columns) {
    if (columns.empty()) return;
    const int cols = static_cast<int>(columns.size());
    auto group = [&](int c0) {
      detail::ColumnPointers<T> c{};
      for (; c.n < detail::kFusedColumns && c0 + c.n < cols; ++c.n) c.p[c.n] = columns[c0 + c.n];
      return c;
    };
    refresh_columns(
        cols,
        [&](const RecordBuffer<Space>& out, int sent) {
          for (int c0 = 0; c0 < cols; c0 += detail::kFusedColumns)
            detail::pack_columns<Space>(group(c0), send_slots_, sent, out, c0);
        },
        [&](const RecordBuffer<Space>& in) {
          for (int c0 = 0; c0 < cols; c0 += detail::kFusedColumns)
            detail::unpack_columns<Space>(group(c0), ghost_slots_, n_ghost_, in, c0);
        });
  }
  // The same for 1D Views of one type chosen at run time.
  template <class View>
  void refresh(const std::vector<View>& views) {
    static_assert(View::rank == 1, "one value per particle");
    std::vector<typename View::value_type*> columns;
    for (const auto& v : views) columns.push_back(v.data());
    refresh(columns);
  }

  // The other way: each ghost's v (one value per slot, after locate()) goes
  // back to its owner, who keeps the largest of its own and those of its ghosts
  // (a max: the same whatever the order of arrival).
  void return_max(const IndexView<Space>& v) {
    const int sent = n_send_;
    const RecordBuffer<Space> out = buffer(out_store_, n_ghost_, 1, "ksph::dist::out");
    const auto ghosts = ghost_slots_;
    Kokkos::parallel_for(
        "ksph::dist::pack_back", Kokkos::RangePolicy<Space>(0, n_ghost_),
        KOKKOS_LAMBDA(int k) { out(k, 0) = v(ghosts(k)); });
    const RecordBuffer<Space> in = buffer(in_store_, sent, 1, "ksph::dist::in");
    transfer(out, rows_from_, in, rows_to_, 1);
    const auto owners = send_slots_;
    Kokkos::parallel_for(
        "ksph::dist::unpack_back", Kokkos::RangePolicy<Space>(0, sent), KOKKOS_LAMBDA(int k) {
          const int got = static_cast<int>(in(k, 0));
          auto& mine = v(owners(k));
          if (got > mine) Kokkos::atomic_fetch_max(&mine, got);  // a particle may be a ghost on several ranks
        });
  }

  // Back to the owned particles: the owned ones outside the slots the owned
  // block had (front .. front + n_own - 1) move into the ghosts' slots inside it
  // (the next cell list sorts them by id, so their order changes no result; a
  // whole reorder cost a copy of every attribute), and the front slots go.
  void drop_ghosts(Particles& ps) {
    if (!has_ghosts_) return;
    if (located_) {
      // owned_slots_: the owned slots ascending, then the ghosts' ascending. The a owned
      // slots below the block are the first of the first list, the b above it its last;
      // the a + b ghost slots inside the block follow the front - a ghosts below it.
      int below = 0, below_end = 0;
      Kokkos::deep_copy(below, Kokkos::subview(owned_before_, n_front_));
      Kokkos::deep_copy(below_end, Kokkos::subview(owned_before_, n_front_ + n_own_));
      const int a = below, b = n_own_ - below_end, holes = n_own_ + n_front_ - a;
      using Range = std::pair<int, int>;
      ps.move_rows(Kokkos::subview(owned_slots_, Range(holes, holes + a)),
                   Kokkos::subview(owned_slots_, Range(0, a)), a);
      ps.move_rows(Kokkos::subview(owned_slots_, Range(holes + a, holes + a + b)),
                   Kokkos::subview(owned_slots_, Range(n_own_ - b, n_own_)), b);
    }
    ps.pop_front(n_front_);
    ps.resize(n_own_);
    n_ghost_ = n_front_ = 0;
    has_ghosts_ = located_ = false;
  }

  // Totals over the run on this rank: particles sent away, ghost rows received
  // (over ghost_sets() gatherings), and the payload of every exchange: bytes
  // sent and received, messages sent (one per other rank with rows for it).
  long migrated() const { return migrated_; }
  long ghost_rows() const { return ghost_rows_; }
  long ghost_sets() const { return ghost_sets_; }
  // (domain cell, nearby box) pairs of the halo that active regions left out, over the gatherings
  long halo_boxes_left_out() const { return halo_boxes_left_out_; }
  long bytes_sent() const { return bytes_sent_; }
  long bytes_received() const { return bytes_received_; }
  long messages_sent() const { return messages_sent_; }

 private:
  std::vector<int> cells_of(const Particles& ps, int count) const {
    return detail::host_domain_cells<Dim, Space>(ps.position(), count, map_.grid());
  }

  template <class Pack, class Unpack>
  void refresh_columns(int cols, const Pack& pack, const Unpack& unpack) {
    const int sent = n_send_;
    const RecordBuffer<Space> out = buffer(out_store_, sent, cols, "ksph::dist::out");
    pack(out, sent);
    const RecordBuffer<Space> in = buffer(in_store_, n_ghost_, cols, "ksph::dist::in");
    transfer(out, rows_to_, in, rows_from_, cols);
    unpack(in);
  }

  // rows x cols of a message buffer kept between exchanges: a fresh allocation
  // each time faulted its pages in again (on one node most of the exchange).
  // Valid until the next call with the same store.
  using Store = Kokkos::View<double*, typename Space::memory_space>;
  static RecordBuffer<Space> buffer(Store& store, long rows, int cols, const char* name) {
    detail::grow(store, static_cast<std::size_t>(std::max(1L, rows)) * cols, name);
    return RecordBuffer<Space>(store.data(), std::max(1L, rows), cols);
  }

  // Particles idx(0..count-1) (rows_to[r] for rank r, in rank order) as records (of the
  // attributes in sent; null: all) -> the records other ranks sent here (returns how many).
  int exchange(const Particles& ps, const IndexView<Space>& idx, int count, const std::vector<long>& rows_to,
               RecordBuffer<Space>& in, std::vector<long>& rows_from, const FieldSet* sent = nullptr) {
    comm_.exchange_counts(rows_to, rows_from);
    long got = 0;
    for (long c : rows_from) got += c;
    const int cols = Records::columns(ps, sent);
    const RecordBuffer<Space> out = buffer(out_store_, count, cols, "ksph::dist::out");
    if (count > 0) Records::pack(ps, idx, count, out, sent);
    in = buffer(in_store_, got, cols, "ksph::dist::in");
    transfer(out, rows_to, in, rows_from, cols);
    return static_cast<int>(got);
  }

  // Host memory goes to MPI as it is; device memory through host copies, or
  // directly where the MPI reads device memory (KSPH_MPI_DEVICE_BUFFERS).
  void transfer(const RecordBuffer<Space>& out, const std::vector<long>& rows_to,
                const RecordBuffer<Space>& in, const std::vector<long>& rows_from, int cols) {
    std::vector<long> to(rows_to), from(rows_from);
    for (auto& c : to) c *= cols;
    for (auto& c : from) c *= cols;
    for (int r = 0; r < comm_.size(); ++r) {
      if (r == comm_.rank()) continue;
      bytes_sent_ += to[r] * static_cast<long>(sizeof(double));
      bytes_received_ += from[r] * static_cast<long>(sizeof(double));
      messages_sent_ += to[r] > 0;
    }
#ifdef KSPH_MPI_DEVICE_BUFFERS
    constexpr bool direct = true;
#else
    constexpr bool direct =
        Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible;
#endif
    if constexpr (direct) {
      Kokkos::fence();  // the packing kernels have written `out`
      comm_.alltoallv(out.data(), to, in.data(), from);
    } else {
      auto ho = Kokkos::create_mirror_view(out);
      Kokkos::deep_copy(ho, out);
      auto hi = Kokkos::create_mirror_view(in);
      comm_.alltoallv(ho.data(), to, hi.data(), from);
      Kokkos::deep_copy(in, hi);
    }
  }

  // Drops particles leave[0..] (ascending) and keeps the others as 0..k-1: the
  // kept ones beyond k fill the slots of those that leave below k (their order
  // changes no result, as in drop_ghosts). Host work O(leavers), not O(particles).
  void compact(Particles& ps, const std::vector<int>& leave) {
    const int n = static_cast<int>(ps.size()), k = n - static_cast<int>(leave.size());
    std::vector<int> holes, movers;
    std::size_t j = 0;
    for (; j < leave.size() && leave[j] < k; ++j) holes.push_back(leave[j]);
    for (int i = k; i < n; ++i) {  // the kept ones beyond k, ascending
      if (j < leave.size() && leave[j] == i)
        ++j;
      else
        movers.push_back(i);
    }
    if (!holes.empty())
      ps.move_rows(detail::to_device<Space>(holes, "ksph::dist::holes"),
                   detail::to_device<Space>(movers, "ksph::dist::movers"), static_cast<int>(holes.size()));
    ps.resize(k);
  }

  const Comm& comm_;
  DomainMap<Dim, Space> map_;
  int n_own_ = 0, n_ghost_ = 0, n_front_ = 0;  // n_front_: ghosts in front of the owned block
  bool has_ghosts_ = false, located_ = false;
  int n_send_ = 0;  // ghosts this rank sent (send_idx_'s first n_send_)
  std::vector<long> rows_to_, rows_from_, migrated_rows_;
  IndexView<Space> send_idx_, where_, owned_slots_, send_slots_, ghost_slots_, owned_flag_, owned_before_;
  IndexView<Space> ghost_dest_, ghost_ahead_;  // the slot each arriving ghost took (when some went in front)
  Store out_store_, in_store_;                 // message buffers (buffer())
  detail::SortKeyView<Space> key_{"ksph::dist::key"};  // the pivot's (cell, id)
  detail::DeviceHalo<Dim, Space> device_halo_;         // the last gathering's halo lists
  detail::FlagView<Space> near_flags_;                 // per owned particle: the nearby ranks' halos it is in
  mutable Kokkos::View<double*, Space> support_most_;  // largest_support()'s per domain cell
  mutable IndexView<Space> support_cells_;             // and per particle
  IndexView<Space> owner_of_, leavers_;                // find_leavers(): per particle, per leaver
  long migrated_ = 0, ghost_rows_ = 0, ghost_sets_ = 0, halo_boxes_left_out_ = 0, recuts_ = 0;
  long bytes_sent_ = 0, bytes_received_ = 0, messages_sent_ = 0;  // counted in transfer()
  double imbalance_ = 1.0;
};

}  // namespace ksph
