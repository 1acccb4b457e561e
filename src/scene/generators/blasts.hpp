#pragma once
// Scene kinds "sedov_blast" and "noh" (2D/3D).
//  sedov_blast: uniform cold gas (rho0, P0 -> 0) with energy E deposited, kernel
//    weighted, in the particles near the origin; shock radius
//    R_s = xi0 (E t^2 / rho0)^(1/(d+2)) and the density profile from the
//    Sedov-Taylor solution (analysis/sedov_taylor.hpp).
//  noh: rho0 = 1, v = -r_hat, P ~ 0; post-shock rho = ((g+1)/(g-1))^d behind the
//    shock at r_s = (g-1)/2 t; pre-shock rho = (1 + t/r)^(d-1).
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "analysis/sedov_taylor.hpp"
#include "scene/box_keys.hpp"
#include "scene/generators/lattice.hpp"
#include "scene/host_state.hpp"
#include "scene/scene.hpp"
#include "sim/initial_conditions.hpp"

namespace ksph {

template <int Dim>
InitialConditions<Dim> generate_sedov(SceneDoc& doc, const Scene& scene) {
  if (Dim < 2) throw SceneError(doc.file() + ": kind 'sedov_blast' needs scene.dimension = 2 or 3");
  std::array<double, Dim> lo, hi;
  lo.fill(-0.5), hi.fill(0.5);
  const Box<Dim> box = read_box<Dim>(doc, lo, hi, {"periodic"});
  const double n = static_cast<double>(doc.get_int("initial.n", Dim == 2 ? 64 : 24, 1));
  const double rho0 = doc.get_double_in("initial.rho", 1.0, 0.0, 1e300);
  const double P0 = doc.get_double_in("initial.P", 1e-5, 0.0, 1e300);
  const double E = doc.get_double_in("initial.energy", 1.0, 0.0, 1e300);
  const double cell = lattice_cell_volume<Dim>(box, n);
  const double eta = initial_eta(scene);
  const double h = eta * std::pow(cell, 1.0 / Dim);
  const double gamma = scene.physics.gamma;
  InitialConditions<Dim> ic;
  ic.box = box;
  for_each_lattice_point<Dim>(
      box, n, [&](const std::array<double, Dim>& x) { ic.add(x, {}, rho0 * cell, rho0, P0, h); });
  // deposit E with Gaussian-like weights over the particles within 2h of the centre
  std::vector<double> w(ic.size(), 0.0);
  double wsum = 0;
  for (std::size_t i = 0; i < ic.size(); ++i) {
    double r2 = 0;
    for (int d = 0; d < Dim; ++d) r2 += ic.x[i][d] * ic.x[i][d];
    if (r2 < 4 * h * h) w[i] = std::exp(-r2 / (h * h)), wsum += w[i];
  }
  for (std::size_t i = 0; i < ic.size(); ++i)
    if (w[i] > 0) ic.P[i] += (gamma - 1.0) * rho0 * (E * w[i] / wsum) / ic.m[i];  // P = (g-1) rho u
  return ic;
}

// Shock radius (the mean radius, from the box centre, of the densest 1 % of
// the particles: the densest one alone scatters by a smoothing length over the
// shell) against R_s(t), and the density against the Sedov-Taylor solution: L1
// over 64 radial bins out to 1.25 R_s of the bins' mean density against the
// exact density at the bin centre.
template <int Dim>
AnalysisResult analyze_sedov(SceneDoc& doc, const Scene& scene, const HostState<Dim>& st) {
  const double rho0 = doc.get_double("initial.rho", 1.0), E = doc.get_double("initial.energy", 1.0);
  const SedovTaylor exact(Dim, scene.physics.gamma);
  std::size_t peak = 0;
  std::vector<double> r(st.rho.size());
  for (std::size_t i = 0; i < st.rho.size(); ++i) {
    double r2 = 0;
    for (int d = 0; d < Dim; ++d) {  // from the box centre (the origin of the built-in scene)
      const double dx = st.x[d][i] - (st.box.lo[d] + 0.5 * st.box.extent[d]);
      r2 += dx * dx;
    }
    r[i] = std::sqrt(r2);
    if (st.rho[i] > st.rho[peak]) peak = i;
  }
  const double rs = exact.shock_radius(E, rho0, st.time);
  constexpr int kBins = 64;
  const double width = 1.25 * rs / kBins;
  std::vector<double> sum(kBins, 0.0);
  std::vector<int> count(kBins, 0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const int b = static_cast<int>(r[i] / width);
    if (b < kBins) sum[b] += st.rho[i], ++count[b];
  }
  double l1 = 0;
  int bins = 0;
  for (int b = 0; b < kBins; ++b) {
    if (!count[b]) continue;
    l1 += std::fabs(sum[b] / count[b] - exact.sample((b + 0.5) * width, st.time, E, rho0).rho);
    ++bins;
  }
  std::vector<std::size_t> order(r.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const std::size_t top = std::max<std::size_t>(1, r.size() / 100);
  std::nth_element(order.begin(), order.begin() + (top - 1), order.end(), [&](std::size_t a, std::size_t b) {
    return st.rho[a] > st.rho[b] || (st.rho[a] == st.rho[b] && a < b);
  });
  double shell = 0;
  for (std::size_t k = 0; k < top; ++k) shell += r[order[k]];
  return {{{"shock_radius", r.empty() ? 0.0 : shell / top},
           {"peak_density", st.rho[peak]},
           {"shock_radius_exact", rs},
           {"L1_rho_binned", bins ? l1 / bins : 0.0},
           {"L1_rho_binned_normalised", bins ? l1 / bins / rho0 : 0.0}},
          {}};
}

template <int Dim>
InitialConditions<Dim> generate_noh(SceneDoc& doc, const Scene& scene) {
  if (Dim < 2) throw SceneError(doc.file() + ": kind 'noh' needs scene.dimension = 2 or 3");
  std::array<double, Dim> lo, hi;
  lo.fill(-1.0), hi.fill(1.0);
  const Box<Dim> box = read_box<Dim>(doc, lo, hi, {"wall"});
  const double n = static_cast<double>(doc.get_int("initial.n", Dim == 2 ? 32 : 12, 1));
  const double P0 = doc.get_double_in("initial.P", 1e-6, 0.0, 1e300);
  const double cell = lattice_cell_volume<Dim>(box, n);
  const double eta = initial_eta(scene);
  InitialConditions<Dim> ic;
  ic.box = box;
  for_each_lattice_point<Dim>(box, n, [&](const std::array<double, Dim>& x) {
    double r = 0;
    for (int d = 0; d < Dim; ++d) r += x[d] * x[d];
    r = std::sqrt(r);
    std::array<double, Dim> v{};
    for (int d = 0; d < Dim; ++d) v[d] = r > 0 ? -x[d] / r : 0.0;
    ic.add(x, v, cell, 1.0, P0, eta * std::pow(cell, 1.0 / Dim));
  });
  return ic;
}

// Density L1 against the exact solution for r < min(0.8 r_box, pre-shock region not
// yet reached by the boundary's rarefaction), and the central deficit separately.
template <int Dim>
AnalysisResult analyze_noh(SceneDoc&, const Scene& scene, const HostState<Dim>& st) {
  const double g = scene.physics.gamma, t = st.time;
  const double rs = 0.5 * (g - 1.0) * t, post = std::pow((g + 1.0) / (g - 1.0), Dim);
  const double rmax = std::max(0.5 - t, rs + 0.05);
  double err = 0, plateau = 0, centre = 0;
  std::size_t count = 0, n_plateau = 0, n_centre = 0;
  for (std::size_t i = 0; i < st.rho.size(); ++i) {
    double r = 0;
    for (int d = 0; d < Dim; ++d) r += st.x[d][i] * st.x[d][i];
    r = std::sqrt(r);
    if (r > rmax || r == 0) continue;
    const double exact = r < rs ? post : std::pow(1.0 + t / r, Dim - 1);
    err += std::fabs(st.rho[i] - exact);
    ++count;
    if (r < 0.5 * rs && r > 0.2 * rs) plateau += st.rho[i], ++n_plateau;
    if (r < 0.1 * rs) centre += st.rho[i], ++n_centre;
  }
  return {{{"L1_rho", count ? err / count : 0.0},
           {"plateau_density", n_plateau ? plateau / n_plateau : 0.0},
           {"plateau_density_exact", post},
           {"central_density", n_centre ? centre / n_centre : 0.0},
           {"shock_radius_exact", rs}}};
}

}  // namespace ksph
