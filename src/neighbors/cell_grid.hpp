#pragma once
// A uniform grid of cells over a Box. Cells are `width` wide across (y, z) and
// width / x_split wide along x: the neighbour windows walk rows of cells along
// x, and the fine x cells trim each row to within width / x_split of the
// search sphere without searching inside the row (see neighbors/windows.hpp).
// Trivially copyable, so kernels capture it by value.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/box.hpp"
#include "core/kokkos_compat.hpp"

namespace ksph {

// Fine cells along x per coarse cell: past 8 the trimmed windows gain little
// (3.23 -> 3.11 candidates per neighbour at 16) and the offsets grow.
inline constexpr int kXSplit = 8;

template <int Dim>
struct CellGrid {
  double lo[Dim];
  double extent[Dim];
  double inv_extent[Dim];
  double inv_cell[Dim];  // cells per unit length
  int n[Dim];            // cells per axis
  bool periodic[Dim];
  bool wall[Dim];  // reflecting walls on a non-periodic axis
  int total;       // number of cells
  int x_split;     // fine cells along x per coarse cell
  double width;    // coarse cell width (at least the search radius the grid was made for)

  // Cell coordinate along axis d of a point inside the box (periodic axes:
  // inside [lo, hi), which CellList::build ensures). Clamped, so round-off at
  // the upper edge never yields a cell the point is not next to. Monotone in x,
  // so an interval's end cells bracket the cells of every point inside it.
  KOKKOS_INLINE_FUNCTION int coord(double x, int d) const {
    const double c = math::floor((x - lo[d]) * inv_cell[d]);
    return c < 0.0 ? 0 : (c >= n[d] ? n[d] - 1 : static_cast<int>(c));
  }
  // A position along axis d as the bin sees it: on a periodic axis the upper
  // face is the lower face (the same point's image).
  KOKKOS_INLINE_FUNCTION double on_grid(double x, int d) const {
    return periodic[d] && x >= lo[d] + extent[d] ? lo[d] : x;
  }
  // The cell a bin sorts a point into.
  KOKKOS_INLINE_FUNCTION int cell_of(const double (&p)[Dim]) const {
    int c[Dim];
    for (int d = 0; d < Dim; ++d) c[d] = coord(on_grid(p[d], d), d);
    return linear(c);
  }
  // Axis 0 runs fastest, so the cells adjacent along x are neighbours in memory.
  KOKKOS_INLINE_FUNCTION int linear(const int (&c)[Dim]) const {
    int idx = c[Dim - 1];
    for (int d = Dim - 2; d >= 0; --d) idx = idx * n[d] + c[d];
    return idx;
  }
  KOKKOS_INLINE_FUNCTION void coords(int idx, int (&c)[Dim]) const {
    for (int d = 0; d < Dim; ++d) {
      c[d] = idx % n[d];
      idx /= n[d];
    }
  }
  // Minimum-image separation along axis d.
  KOKKOS_INLINE_FUNCTION double wrap(double dx, int d) const {
    return periodic[d] ? dx - extent[d] * math::floor(dx * inv_extent[d] + 0.5) : dx;
  }
  // Lower edge of cell c along axis d.
  KOKKOS_INLINE_FUNCTION double cell_lo(int c, int d) const { return lo[d] + c / inv_cell[d]; }
};

// Builds the grid for a typical search radius. Any radius works with any grid
// (the windows follow each particle's own radius); the width only sets the
// cost. Cells are at least `width` wide across, and the cell count is capped
// near the particle count so sparse or tiny-radius runs do not allocate a huge
// empty grid. Throws std::invalid_argument on bad input.
template <int Dim>
CellGrid<Dim> make_cell_grid(const Box<Dim>& box, double width, std::size_t n_particles,
                             int x_split = kXSplit) {
  box.validate();
  if (!(width > 0.0) || !std::isfinite(width))
    throw std::invalid_argument("neighbour search: cell width must be a finite number > 0 (got " +
                                std::to_string(width) + ")");
  if (x_split < 1) throw std::invalid_argument("neighbour search: x_split must be >= 1");
  for (int d = 0; d < Dim; ++d)
    if (box.periodic[d] && width > 0.5 * box.extent[d])
      throw std::invalid_argument("neighbour search: radius " + std::to_string(width) +
                                  " exceeds half the periodic box along axis " + std::to_string(d) + " (" +
                                  std::to_string(0.5 * box.extent[d]) +
                                  "); a particle would see its neighbours' periodic images twice");
  CellGrid<Dim> g{};
  const double max_cells = 2.0 * static_cast<double>(n_particles) + 64.0;
  for (;;) {
    double cells = 1.0;
    for (int d = 0; d < Dim; ++d)
      cells *= std::max(1.0, std::floor(box.extent[d] / width)) * (d == 0 ? x_split : 1);
    if (cells <= max_cells) break;
    width *= 1.25;
  }
  g.total = 1;
  for (int d = 0; d < Dim; ++d) {
    g.lo[d] = box.lo[d];
    g.extent[d] = box.extent[d];
    g.inv_extent[d] = 1.0 / box.extent[d];
    g.periodic[d] = box.periodic[d];
    g.wall[d] = box.wall[d] && !box.periodic[d];
    g.n[d] = std::max(1, static_cast<int>(std::floor(box.extent[d] / width))) * (d == 0 ? x_split : 1);
    g.inv_cell[d] = g.n[d] / box.extent[d];
    g.total *= g.n[d];
  }
  g.x_split = x_split;
  g.width = width;
  return g;
}

// The largest search radius a periodic box allows: beyond half the box a
// particle would see a neighbour's periodic images twice.
template <int Dim>
double max_search_radius(const Box<Dim>& box) {
  double r = std::numeric_limits<double>::max();
  for (int d = 0; d < Dim; ++d)
    if (box.periodic[d]) r = std::min(r, 0.5 * box.extent[d]);
  return r;
}

}  // namespace ksph
