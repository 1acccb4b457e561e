#pragma once
// The Views a physics kernel reads and writes, gathered in one trivially
// copyable struct that kernels capture by value. Attributes the run did not
// allocate stay empty Views and are never touched.
#include "core/particle_set.hpp"

namespace ksph {

template <int Dim, class Space>
struct FluidViews {
  CoordView<Dim, Space> x;
  VectorView<Dim, Space> v, a;
  ScalarView<Space> m, rho, h, u, A, P, c, omega, thermal_rate, alpha, alpha_rate, divv, curlv, vsig, nnb;

  static FluidViews from(const ParticleSet<Dim, Space>& ps) {
    FluidViews f;
    f.x = ps.position();
    f.v = ps.velocity();
    f.m = ps.mass();
    auto opt = [&](Scalar s) { return ps.has(s) ? ps.scalar(s) : ScalarView<Space>(); };
    if (ps.has(Vector::Acceleration)) f.a = ps.vector(Vector::Acceleration);
    f.rho = opt(Scalar::Density);
    f.h = opt(Scalar::SmoothingLength);
    f.u = opt(Scalar::InternalEnergy);
    f.A = opt(Scalar::Entropy);
    f.P = opt(Scalar::Pressure);
    f.c = opt(Scalar::SoundSpeed);
    f.omega = opt(Scalar::Omega);
    f.thermal_rate = opt(Scalar::ThermalRate);
    f.alpha = opt(Scalar::ViscosityAlpha);
    f.alpha_rate = opt(Scalar::AlphaRate);
    f.divv = opt(Scalar::DivV);
    f.curlv = opt(Scalar::CurlV);
    f.vsig = opt(Scalar::SignalSpeed);
    f.nnb = opt(Scalar::NeighborCount);
    return f;
  }
};

}  // namespace ksph
