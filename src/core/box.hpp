#pragma once
// The simulation domain: an axis-aligned box, periodic or walled per axis.
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ksph {

template <int Dim>
struct Box {
  std::array<double, Dim> lo{};
  std::array<double, Dim> extent{};
  std::array<bool, Dim> periodic{};
  // Reflecting walls on the faces of non-periodic axes: the neighbour loop adds
  // mirror ghosts, the drift reflects particles that cross. Without a wall a
  // non-periodic face is open (no ghosts).
  std::array<bool, Dim> wall{};

  double hi(int d) const { return lo[d] + extent[d]; }
  double volume() const {
    double v = 1.0;
    for (int d = 0; d < Dim; ++d) v *= extent[d];
    return v;
  }
  // Throws std::invalid_argument naming the axis on a zero, negative or non-finite extent.
  void validate() const {
    for (int d = 0; d < Dim; ++d) {
      if (!std::isfinite(lo[d]) || !std::isfinite(extent[d]) || !(extent[d] > 0.0))
        throw std::invalid_argument("box: extent along axis " + std::to_string(d) +
                                    " must be a finite number > 0 (got " + std::to_string(extent[d]) +
                                    ", lower corner " + std::to_string(lo[d]) + ")");
    }
  }
};

// The boundary of each axis by its scene name.
template <int Dim>
std::vector<std::string> box_boundary(const Box<Dim>& b) {
  std::vector<std::string> out;
  for (int d = 0; d < Dim; ++d) out.push_back(b.periodic[d] ? "periodic" : (b.wall[d] ? "wall" : "open"));
  return out;
}

// The box as kernels capture it (plain arrays, trivially copyable).
template <int Dim>
struct DeviceBox {
  double lo[Dim], extent[Dim];
  bool periodic[Dim];

  explicit DeviceBox(const Box<Dim>& b) {
    for (int d = 0; d < Dim; ++d) lo[d] = b.lo[d], extent[d] = b.extent[d], periodic[d] = b.periodic[d];
  }
};

}  // namespace ksph
