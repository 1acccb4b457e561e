#pragma once
// Which rank owns which part of the box: a fixed grid of domain cells (2^b per
// axis) ordered along a Morton curve and cut into contiguous pieces of equal
// work (parallel/work_model.hpp), so each rank holds a compact region and a
// cut moves only a few cells. Also, per domain cell, the other ranks whose cells lie within a
// halo width W of it (per axis, minimum image on periodic axes) and those
// cells' boxes: a particle within W of one of them is sent there as a ghost.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/box.hpp"
#include "core/kokkos_compat.hpp"
#include "core/types.hpp"

namespace ksph {

// Domain cell of a point (trivially copyable; kernels capture it).
template <int Dim>
struct DomainGrid {
  double lo[Dim], inv_width[Dim];
  int n;  // cells per axis
  KOKKOS_INLINE_FUNCTION int cell(const double (&x)[Dim]) const {
    int idx = 0;
    for (int d = Dim - 1; d >= 0; --d) {
      int c = static_cast<int>(math::floor((x[d] - lo[d]) * inv_width[d]));
      c = c < 0 ? 0 : (c >= n ? n - 1 : c);
      idx = idx * n + c;
    }
    return idx;
  }
};

template <int Dim, class Space>
class DomainMap {
 public:
  DomainMap() = default;
  DomainMap(const Box<Dim>& box, int ranks) : box_(box), ranks_(ranks) {
    // at least 64 domain cells per rank: a cut falls within 1/64 of a rank's share
    int bits = 1;
    while (std::pow(2.0, bits * Dim) < 64.0 * ranks && bits < 20 / Dim + 1) ++bits;
    grid_.n = 1 << bits;
    for (int d = 0; d < Dim; ++d) {
      grid_.lo[d] = box.lo[d];
      grid_.inv_width[d] = grid_.n / box.extent[d];
    }
    cells_ = 1;
    for (int d = 0; d < Dim; ++d) cells_ *= grid_.n;
    morton_.resize(cells_);
    for (int c = 0; c < cells_; ++c) morton_[c] = c;
    std::sort(morton_.begin(), morton_.end(), [&](int a, int b) { return key(a) < key(b); });
    owner_host_.assign(cells_, 0);
    owner_ = IndexView<Space>("ksph::domain::owner", cells_);
  }

  const DomainGrid<Dim>& grid() const { return grid_; }
  int cells() const { return cells_; }
  int ranks() const { return ranks_; }
  const std::vector<int>& owners() const { return owner_host_; }
  IndexView<Space> owner_view() const { return owner_; }

  // Cuts the Morton order into `ranks` pieces of about equal weight
  // (weights[c]: the particles, or the work, of domain cell c, summed over ranks).
  void cut(const std::vector<double>& weights) {
    double total = 0.0;
    for (double w : weights) total += w;
    double before = 0.0;
    for (int k = 0; k < cells_; ++k) {
      const int c = morton_[k];
      // a cell goes to the rank whose share holds its middle
      const double mid = before + 0.5 * weights[c];
      int r = total > 0 ? static_cast<int>(mid * ranks_ / total)
                        : static_cast<int>(static_cast<long>(k) * ranks_ / cells_);
      owner_host_[c] = std::min(ranks_ - 1, std::max(0, r));
      before += weights[c];
    }
    auto h = Kokkos::create_mirror_view(owner_);
    for (int c = 0; c < cells_; ++c) h(c) = owner_host_[c];
    Kokkos::deep_copy(owner_, h);
    halo_valid_ = false;
  }
  // The weight each rank holds under the current cut.
  std::vector<double> loads(const std::vector<double>& weights) const {
    std::vector<double> load(ranks_, 0.0);
    for (int c = 0; c < cells_; ++c) load[owner_host_[c]] += weights[c];
    return load;
  }

  // For each domain cell that rank `me` owns, the other ranks with a cell
  // within width w of it along every axis, and those cells' boxes (in the
  // frame of the cell: periodic images placed beside it, open beyond a wall,
  // where clamped particles sit). The lists are rebuilt only when the cut or
  // the cells within reach change (w changes at every evaluation, they rarely).
  void set_halo_width(double w, int me) {
    double cw[Dim];
    int reach[Dim];
    for (int d = 0; d < Dim; ++d) {
      cw[d] = box_.extent[d] / grid_.n;
      reach[d] = std::min(grid_.n, static_cast<int>(std::floor(w / cw[d])) + 1);
    }
    halo_width_ = w;
    if (halo_valid_ && me == halo_rank_ && std::equal(reach, reach + Dim, halo_reach_)) return;
    halo_valid_ = true;
    halo_rank_ = me;
    std::copy(reach, reach + Dim, halo_reach_);
    target_offsets_.assign(cells_ + 1, 0);
    targets_.clear();
    boxes_.clear();
    std::vector<std::vector<double>> near(ranks_);  // per rank: its boxes near cell c
    for (int c = 0; c < cells_; ++c) {
      target_offsets_[c + 1] = target_offsets_[c];
      if (owner_host_[c] != me) continue;
      int cc[Dim];
      int rest = c;
      for (int d = 0; d < Dim; ++d) cc[d] = rest % grid_.n, rest /= grid_.n;
      for (auto& b : near) b.clear();
      int o[Dim];
      for (int d = 0; d < Dim; ++d) o[d] = -reach[d];
      for (;;) {
        bool inside = true;
        int idx = 0;
        double lo[Dim], hi[Dim];
        for (int d = Dim - 1; d >= 0; --d) {
          const int img = cc[d] + o[d];
          int q = img;
          if (box_.periodic[d])
            q = ((q % grid_.n) + grid_.n) % grid_.n;
          else if (q < 0 || q >= grid_.n)
            inside = false;
          idx = idx * grid_.n + q;
          lo[d] = box_.lo[d] + img * cw[d];
          hi[d] = lo[d] + cw[d];
          if (!box_.periodic[d] && q == 0) lo[d] = -HUGE_VAL;
          if (!box_.periodic[d] && q == grid_.n - 1) hi[d] = HUGE_VAL;
        }
        if (inside && owner_host_[idx] != me) {
          auto& b = near[owner_host_[idx]];
          b.insert(b.end(), lo, lo + Dim);
          b.insert(b.end(), hi, hi + Dim);
        }
        int d = 0;
        while (d < Dim && ++o[d] > reach[d]) o[d] = -reach[d], ++d;
        if (d == Dim) break;
      }
      for (int r = 0; r < ranks_; ++r) {
        if (near[r].empty()) continue;
        const int first = static_cast<int>(boxes_.size() / (2 * Dim));
        boxes_.insert(boxes_.end(), near[r].begin(), near[r].end());
        targets_.push_back({r, first, static_cast<int>(boxes_.size() / (2 * Dim))});
      }
      target_offsets_[c + 1] = static_cast<int>(targets_.size());
    }
  }

  // A rank that may take some particles of a domain cell as ghosts, and its
  // nearby cells' boxes (boxes first..last).
  struct HaloTarget {
    int rank, first, last;
  };
  // targets of cell c: halo_targets()[halo_target_offsets()[c] .. [c + 1]), ranks ascending
  const std::vector<int>& halo_target_offsets() const { return target_offsets_; }
  const std::vector<HaloTarget>& halo_targets() const { return targets_; }
  // A point is within the halo of target t when it lies within w of one of its
  // boxes along every axis: the rank's particles search at most w per axis
  // (their support and the one cell a window may reach past it), so every
  // particle of every window they sweep is there, as on one rank.
  bool within_halo(const HaloTarget& t, const double (&x)[Dim]) const {
    for (int b = t.first; b < t.last; ++b) {
      const double* lo = &boxes_[2 * Dim * b];
      const double* hi = lo + Dim;
      bool near = true;
      for (int d = 0; d < Dim && near; ++d) near = x[d] >= lo[d] - halo_width_ && x[d] <= hi[d] + halo_width_;
      if (near) return true;
    }
    return false;
  }

 private:
  std::uint64_t key(int c) const {
    int cc[Dim];
    for (int d = 0; d < Dim; ++d) cc[d] = c % grid_.n, c /= grid_.n;
    std::uint64_t k = 0;
    for (int b = 20; b >= 0; --b)
      for (int d = Dim - 1; d >= 0; --d) k = (k << 1) | ((cc[d] >> b) & 1);
    return k;
  }

  Box<Dim> box_{};
  int ranks_ = 1, cells_ = 1;
  DomainGrid<Dim> grid_{};
  std::vector<int> morton_, owner_host_, target_offsets_;
  std::vector<HaloTarget> targets_;
  std::vector<double> boxes_;  // per box: lo[Dim], hi[Dim]
  IndexView<Space> owner_;
  double halo_width_ = -1.0;
  int halo_rank_ = -1, halo_reach_[Dim] = {};
  bool halo_valid_ = false;  // the target lists hold halo_rank_'s cells within halo_reach_
};

}  // namespace ksph
