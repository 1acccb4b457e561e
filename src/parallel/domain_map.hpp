#pragma once
// Which rank owns which part of the box: a fixed grid of domain cells (2^b per
// axis) ordered along a Morton curve and cut into contiguous pieces of equal
// work (parallel/work_model.hpp), so each rank holds a compact region and a
// cut moves only a few cells. Also, per domain cell, the other ranks whose cells lie within
// the halo (per axis, minimum image on periodic axes) and those cells' boxes:
// a particle within W_c of such a cell c is sent there as a ghost. Each cell
// has its own halo width W_c, from the largest support in it or reaching into
// it (DomainMap::supports_reaching): a blast's hot centre widens the halo of
// the cells near it, not of every cell.
// Under individual steps a region of cells (where particles may be active at a
// substep) can narrow that to the boxes of the region's cells.
#include <algorithm>
#include <array>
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

// The halo's rule for one box (lo[Dim] then hi[Dim] at box): x lies within
// width of it along every axis. Host lists and device ghost pick share it.
template <int Dim>
KOKKOS_INLINE_FUNCTION bool near_box(const double* box, double width, const double (&x)[Dim]) {
  for (int d = 0; d < Dim; ++d)
    if (!(x[d] >= box[d] - width && x[d] <= box[Dim + d] + width)) return false;
  return true;
}

// For each domain cell a rank owns, the other ranks that may take some of its
// particles as ghosts and their nearby cells' boxes (DomainMap::set_halo_widths).
template <int Dim>
struct HaloLists {
  struct Target {
    int rank, first, last;  // boxes first..last
  };
  std::vector<int> offsets;  // targets of cell c: targets[offsets[c] .. offsets[c + 1]), ranks ascending
  std::vector<Target> targets;
  std::vector<double> boxes;   // per box: lo[Dim], hi[Dim]
  std::vector<int> box_cells;  // per box: its domain cell
  std::vector<double> widths;  // per domain cell: its halo width
  double width = -1.0;         // the largest of them (the lists reach that far)

  // A point is within the halo of target t when it lies within the width of
  // one of its boxes' cells along every axis: the cell's particles search at
  // most that far per axis (their support and the one cell a window may reach
  // past it), so every particle of every window they sweep is there, as on one rank.
  bool within(const Target& t, const double (&x)[Dim]) const {
    for (int b = t.first; b < t.last; ++b)
      if (near_box<Dim>(&boxes[2 * Dim * b], widths[box_cells[b]], x)) return true;
    return false;
  }
  // The same lists with only the boxes of the region's cells (flags per domain cell).
  HaloLists narrowed(const std::vector<char>& region) const {
    HaloLists out;
    out.width = width;
    out.widths = widths;
    out.offsets.assign(offsets.size(), 0);
    for (std::size_t c = 0; c + 1 < offsets.size(); ++c) {
      for (int k = offsets[c]; k < offsets[c + 1]; ++k) {
        const int first = static_cast<int>(out.box_cells.size());
        for (int b = targets[k].first; b < targets[k].last; ++b) {
          if (!region[box_cells[b]]) continue;
          const auto box = boxes.begin() + 2 * Dim * b;
          out.boxes.insert(out.boxes.end(), box, box + 2 * Dim);
          out.box_cells.push_back(box_cells[b]);
        }
        const int last = static_cast<int>(out.box_cells.size());
        if (last > first) out.targets.push_back({targets[k].rank, first, last});
      }
      out.offsets[c + 1] = static_cast<int>(out.targets.size());
    }
    return out;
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

  // For each domain cell c, the largest of support[c'] over the cells c' whose
  // particles reach c (c' itself and every cell within support[c'] of it along
  // every axis): support holds each cell's largest support, over every rank.
  // A particle in c then finds every neighbour within that of it, its own and
  // those whose support holds it (force pairs count within either support).
  std::vector<double> supports_reaching(const std::vector<double>& support) const {
    // A box of 2k + 1 cells per axis is one pass of 2k + 1 cells along each
    // axis in turn; sources are grouped by their k (few: supports span a few cells).
    const int n = grid_.n;
    using Reach = std::array<int, Dim>;
    std::vector<Reach> reach(cells_);
    std::vector<Reach> levels;
    for (int c = 0; c < cells_; ++c) {
      if (!(support[c] > 0.0)) continue;
      for (int d = 0; d < Dim; ++d)  // the cell's particles reach k cells out along d
        reach[c][d] = static_cast<int>(std::min<double>(n, std::floor(support[c] * grid_.inv_width[d]) + 1));
      if (std::find(levels.begin(), levels.end(), reach[c]) == levels.end()) levels.push_back(reach[c]);
    }
    std::vector<double> out(cells_, 0.0), a(cells_), b(cells_);
    for (const Reach& k : levels) {
      for (int c = 0; c < cells_; ++c) a[c] = support[c] > 0.0 && reach[c] == k ? support[c] : 0.0;
      int stride = 1;
      for (int d = 0; d < Dim; ++d, stride *= n) {
        const bool wrap = box_.periodic[d], whole = wrap && 2 * k[d] + 1 >= n;
        const int lo = whole ? 0 : -k[d], hi = whole ? n - 1 : k[d];  // offsets; the whole axis once
        for (int c = 0; c < cells_; ++c) {
          const int i = (c / stride) % n;
          double m = 0.0;
          for (int o = lo; o <= hi; ++o) {
            int j = whole ? o : i + o;
            if (wrap)
              j = (j % n + n) % n;
            else if (j < 0 || j >= n)
              continue;
            m = std::max(m, a[c + (j - i) * stride]);
          }
          b[c] = m;
        }
        std::swap(a, b);
      }
      for (int c = 0; c < cells_; ++c) out[c] = std::max(out[c], a[c]);
    }
    return out;
  }

  // For each domain cell that rank `me` owns, the other ranks with a cell
  // within its halo width (widths: per domain cell) along every axis, and those
  // cells' boxes (in the frame of the cell: periodic images placed beside it,
  // open beyond a wall, where clamped particles sit). The lists reach the
  // largest width and are rebuilt only when the cut or the cells within that
  // reach change (the widths change at every evaluation, the lists rarely).
  void set_halo_widths(const std::vector<double>& widths, int me) {
    const double w = *std::max_element(widths.begin(), widths.end());
    double cw[Dim];
    int reach[Dim];
    for (int d = 0; d < Dim; ++d) {
      cw[d] = box_.extent[d] / grid_.n;
      reach[d] = std::min(grid_.n, static_cast<int>(std::floor(w / cw[d])) + 1);
    }
    halo_.width = w;
    halo_.widths = widths;
    if (halo_valid_ && me == halo_rank_ && std::equal(reach, reach + Dim, halo_reach_)) return;
    halo_valid_ = true;
    halo_rank_ = me;
    std::copy(reach, reach + Dim, halo_reach_);
    auto& H = halo_;
    H.offsets.assign(cells_ + 1, 0);
    H.targets.clear();
    H.boxes.clear();
    H.box_cells.clear();
    std::vector<std::vector<double>> near(ranks_);     // per rank: its boxes near cell c
    std::vector<std::vector<int>> near_cells(ranks_);  // and their domain cells
    for (int c = 0; c < cells_; ++c) {
      H.offsets[c + 1] = H.offsets[c];
      if (owner_host_[c] != me) continue;
      int cc[Dim];
      int rest = c;
      for (int d = 0; d < Dim; ++d) cc[d] = rest % grid_.n, rest /= grid_.n;
      for (auto& b : near) b.clear();
      for (auto& b : near_cells) b.clear();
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
          near_cells[owner_host_[idx]].push_back(idx);
        }
        int d = 0;
        while (d < Dim && ++o[d] > reach[d]) o[d] = -reach[d], ++d;
        if (d == Dim) break;
      }
      for (int r = 0; r < ranks_; ++r) {
        if (near[r].empty()) continue;
        const int first = static_cast<int>(H.box_cells.size());
        H.boxes.insert(H.boxes.end(), near[r].begin(), near[r].end());
        H.box_cells.insert(H.box_cells.end(), near_cells[r].begin(), near_cells[r].end());
        H.targets.push_back({r, first, static_cast<int>(H.box_cells.size())});
      }
      H.offsets[c + 1] = static_cast<int>(H.targets.size());
    }
  }

  // The halo lists of the last set_halo_widths.
  const HaloLists<Dim>& halo() const { return halo_; }

  // Flags in `region` (cells() entries) every domain cell within r of x along
  // every axis (periodic images wrapped; beyond a wall the edge cell, where
  // cell() puts such a point).
  void mark_near(std::vector<char>& region, const double (&x)[Dim], double r) const {
    int a[Dim], b[Dim];
    for (int d = 0; d < Dim; ++d) {
      a[d] = static_cast<int>(std::floor((x[d] - r - grid_.lo[d]) * grid_.inv_width[d]));
      b[d] = static_cast<int>(std::floor((x[d] + r - grid_.lo[d]) * grid_.inv_width[d]));
    }
    for_each_cell_in(a, b, [&](int idx) { region[idx] = 1; });
  }
  // The region and every cell within w of one of its cells along every axis
  // (the cells whose particles' neighbours lie within w of the region).
  std::vector<char> dilated(const std::vector<char>& region, double w) const {
    int reach[Dim];
    for (int d = 0; d < Dim; ++d)
      reach[d] = std::min(grid_.n, static_cast<int>(std::floor(w * grid_.inv_width[d])) + 1);
    std::vector<char> out(region);
    for (int c = 0; c < cells_; ++c) {
      if (!region[c]) continue;
      int a[Dim], b[Dim];
      for (int d = 0, rest = c; d < Dim; ++d, rest /= grid_.n)
        a[d] = rest % grid_.n - reach[d], b[d] = rest % grid_.n + reach[d];
      for_each_cell_in(a, b, [&](int idx) { out[idx] = 1; });
    }
    return out;
  }

 private:
  // f(cell) for the cells a[d]..b[d] along each axis: wrapped on a periodic axis
  // (each cell once where the range spans it), clamped to the edge cells beyond a wall.
  template <class F>
  void for_each_cell_in(const int (&a)[Dim], const int (&b)[Dim], const F& f) const {
    const int n = grid_.n;
    int lo[Dim], count[Dim];
    for (int d = 0; d < Dim; ++d) {
      int first = a[d], last = b[d];
      if (box_.periodic[d]) {
        if (last - first + 1 >= n) first = 0, last = n - 1;
      } else {
        first = std::min(n - 1, std::max(0, first)), last = std::min(n - 1, std::max(0, last));
      }
      lo[d] = first, count[d] = last - first + 1;
    }
    int o[Dim] = {};
    for (;;) {
      int idx = 0;
      for (int d = Dim - 1; d >= 0; --d) idx = idx * n + ((lo[d] + o[d]) % n + n) % n;
      f(idx);
      int d = 0;
      while (d < Dim && ++o[d] >= count[d]) o[d] = 0, ++d;
      if (d == Dim) return;
    }
  }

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
  std::vector<int> morton_, owner_host_;
  HaloLists<Dim> halo_;
  IndexView<Space> owner_;
  int halo_rank_ = -1, halo_reach_[Dim] = {};
  bool halo_valid_ = false;  // the target lists hold halo_rank_'s cells within halo_reach_
};

}  // namespace ksph
