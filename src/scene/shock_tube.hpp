#pragma once
// Shock-tube initial conditions: any Riemann problem along x, equal-mass
// particles on a lattice each side of the interface, reflecting walls at the
// tube's ends, periodic across it (2D/3D planar tubes).
#include <cmath>
#include <stdexcept>
#include <string>

#include "analysis/riemann.hpp"
#include "sim/initial_conditions.hpp"

namespace ksph {

struct ShockTubeSetup {
  GasState left{1.0, 0.0, 1.0}, right{0.125, 0.0, 0.1};
  double x_lo = 0.0, x_hi = 1.0, x0 = 0.5;
  int n_left = 400;            // particles along x on the left (1D: in total on the left)
  double width = 0.0;          // 2D/3D: cross-section side; 0 picks a few right-hand spacings
  double eta = 1.2;            // initial h = eta (m/rho)^(1/d)
  bool periodic = false;       // periodic along x (a second interface at the ends), else walls
  bool equal_spacing = false;  // same lattice both sides, masses differ (huge contrasts: LeBlanc)
};

template <int Dim>
InitialConditions<Dim> make_shock_tube(const ShockTubeSetup& s) {
  if (!(s.x_lo < s.x0 && s.x0 < s.x_hi)) throw std::invalid_argument("shock tube: need x_lo < x0 < x_hi");
  if (s.n_left < 1) throw std::invalid_argument("shock tube: n_left must be >= 1");
  if (!(s.left.rho > 0 && s.right.rho > 0 && s.left.P >= 0 && s.right.P >= 0))
    throw std::invalid_argument("shock tube: densities must be > 0 and pressures >= 0");
  // Left lattice spacing dl; equal masses mean the right-hand cell volume is
  // ratio * dl^d. Across the tube the right uses k times the left spacing (k an
  // integer near ratio^(1/d), so both lattices tile the periodic cross-section)
  // and along it ratio / k^(d-1) times.
  const double dl = (s.x0 - s.x_lo) / s.n_left;
  const double ratio = s.equal_spacing ? 1.0 : s.left.rho / s.right.rho;
  const int k = Dim == 1 ? 1 : std::max(1, static_cast<int>(std::lround(std::pow(ratio, 1.0 / Dim))));
  const double dr_x = ratio / std::pow(static_cast<double>(k), Dim - 1) * dl;
  const double dr_t = k * dl;
  int n_across = 1;  // left-lattice cells across the tube
  if (Dim > 1) {
    const double w = s.width > 0 ? s.width : 4.0 * dr_t;
    n_across = std::max(k, static_cast<int>(std::lround(w / dr_t)) * k);
  }
  const double width = n_across * dl;
  const double m_left = s.left.rho * std::pow(dl, Dim);
  const int n_right = static_cast<int>(std::lround((s.x_hi - s.x0) / dr_x));
  if (n_right < 1) throw std::invalid_argument("shock tube: the right side gets no particles");

  InitialConditions<Dim> ic;
  for (int d = 0; d < Dim; ++d) {
    ic.box.lo[d] = d == 0 ? s.x_lo : 0.0;
    ic.box.extent[d] = d == 0 ? s.x_hi - s.x_lo : width;
    ic.box.periodic[d] = d > 0 || s.periodic;
    ic.box.wall[d] = d == 0 && !s.periodic;
  }
  auto fill = [&](double x_start, int nx, double sx, double st, const GasState& g) {
    const double m = s.equal_spacing ? g.rho * sx * std::pow(st, Dim - 1) : m_left;
    const int nt = Dim == 1 ? 1 : static_cast<int>(std::lround(width / st));
    int total = nx;
    for (int d = 1; d < Dim; ++d) total *= nt;
    const double h = s.eta * std::pow(m / g.rho, 1.0 / Dim);
    for (int idx = 0; idx < total; ++idx) {
      std::array<double, Dim> x{}, v{};
      int r = idx;
      x[0] = x_start + (r % nx + 0.5) * sx;
      r /= nx;
      for (int d = 1; d < Dim; ++d) x[d] = (r % nt + 0.5) * st, r /= nt;
      v[0] = g.v;
      ic.add(x, v, m, g.rho, g.P, h);
    }
  };
  fill(s.x_lo, s.n_left, dl, dl, s.left);
  // the right spacing is stretched slightly so the lattice ends on the wall
  fill(s.x0, n_right, (s.x_hi - s.x0) / n_right, dr_t, s.right);
  return ic;
}

}  // namespace ksph
