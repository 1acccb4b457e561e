#pragma once
// A uniform grid of cells over a Box, with cell size >= the search radius.
// Trivially copyable, so kernels capture it by value.
#include <cstddef>
#include <stdexcept>
#include <string>

#include "core/box.hpp"
#include "core/kokkos_compat.hpp"

namespace ksph {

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
  double radius;   // the search radius the grid was made for

  // Cell coordinate along axis d of a point inside the box (periodic axes:
  // inside [lo, hi), which CellList::build ensures). Clamped, so round-off at
  // the upper edge never yields a cell the point is not next to.
  KOKKOS_INLINE_FUNCTION int coord(double x, int d) const {
    const int c = static_cast<int>(math::floor((x - lo[d]) * inv_cell[d]));
    return c < 0 ? 0 : (c >= n[d] ? n[d] - 1 : c);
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
};

// Builds the grid for a search radius. Cells are at least `radius` wide; the
// count is capped near the particle count so sparse or tiny-radius runs do not
// allocate a huge empty grid. Throws std::invalid_argument on bad input.
template <int Dim>
CellGrid<Dim> make_cell_grid(const Box<Dim>& box, double radius, std::size_t n_particles) {
  box.validate();
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("neighbour search: radius must be a finite number > 0 (got " +
                                std::to_string(radius) + ")");
  for (int d = 0; d < Dim; ++d)
    if (box.periodic[d] && radius > 0.5 * box.extent[d])
      throw std::invalid_argument("neighbour search: radius " + std::to_string(radius) +
                                  " exceeds half the periodic box along axis " + std::to_string(d) + " (" +
                                  std::to_string(0.5 * box.extent[d]) +
                                  "); a particle would see its neighbours' periodic images twice");
  CellGrid<Dim> g{};
  double width = radius;
  const double max_cells = 4.0 * static_cast<double>(n_particles) + 64.0;
  for (;;) {
    double cells = 1.0;
    for (int d = 0; d < Dim; ++d) cells *= std::max(1.0, std::floor(box.extent[d] / width));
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
    g.n[d] = std::max(1, static_cast<int>(std::floor(box.extent[d] / width)));
    g.inv_cell[d] = g.n[d] / box.extent[d];
    g.total *= g.n[d];
  }
  g.radius = radius;
  return g;
}

}  // namespace ksph
