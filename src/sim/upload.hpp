#pragma once
// Initial conditions (host) -> a ParticleSet on the device: positions,
// velocities, masses, h, ids 1..n, the thermal variable from rho and P, the
// initial viscosity alpha. Throws std::invalid_argument for an unphysical particle.
#include <stdexcept>
#include <string>

#include "core/particle_set.hpp"
#include "physics/eos.hpp"
#include "physics/options.hpp"
#include "sim/initial_conditions.hpp"

namespace ksph {

template <int Dim, class Space>
ParticleSet<Dim, Space> upload(const InitialConditions<Dim>& ic, const PhysicsOptions& opt) {
  const std::size_t n = ic.size();
  ParticleSet<Dim, Space> ps(n, opt.required_fields());
  auto x = Kokkos::create_mirror_view(ps.position());
  auto v = Kokkos::create_mirror_view(ps.velocity());
  auto m = Kokkos::create_mirror_view(ps.mass());
  auto h = Kokkos::create_mirror_view(ps.scalar(Scalar::SmoothingLength));
  auto id = Kokkos::create_mirror_view(ps.ids());
  const Eos eos = Eos::from(opt);
  const bool has_u = ps.has(Scalar::InternalEnergy), has_A = ps.has(Scalar::Entropy);
  auto th = Kokkos::create_mirror_view(has_u ? ps.scalar(Scalar::InternalEnergy)
                                             : (has_A ? ps.scalar(Scalar::Entropy) : ScalarView<Space>()));
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) x(i, d) = ic.x[i][d], v(i, d) = ic.v[i][d];
    m(i) = ic.m[i];
    h(i) = opt.smoothing == SmoothingMode::Fixed ? opt.h_fixed : ic.h[i];
    id(i) = i + 1;
    if (has_u || has_A) th(i) = eos.thermal_from_pressure(ic.rho[i], ic.P[i]);
    if (!(m(i) > 0.0) || !(h(i) > 0.0) || !(ic.rho[i] > 0.0) || ic.P[i] < 0.0)
      throw std::invalid_argument("initial conditions: particle " + std::to_string(i) +
                                  " needs mass, density, smoothing length > 0 and pressure >= 0");
  }
  Kokkos::deep_copy(ps.position(), x);
  Kokkos::deep_copy(ps.velocity(), v);
  Kokkos::deep_copy(ps.mass(), m);
  Kokkos::deep_copy(ps.scalar(Scalar::SmoothingLength), h);
  Kokkos::deep_copy(ps.ids(), id);
  if (has_u) Kokkos::deep_copy(ps.scalar(Scalar::InternalEnergy), th);
  if (has_A) Kokkos::deep_copy(ps.scalar(Scalar::Entropy), th);
  if (opt.has_alpha_field()) Kokkos::deep_copy(ps.scalar(Scalar::ViscosityAlpha), opt.alpha);
  return ps;
}

}  // namespace ksph
