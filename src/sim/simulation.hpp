#pragma once
// The step loop: kick-drift-kick leapfrog with a global time step,
//   predict: x += (v + a dt/2) dt, v += a dt, thermal += rate dt
//   forces at the predicted state (bin + reorder, density/h, EOS, forces)
//   correct: v += (a_new - a) dt/2, thermal += (rate_new - rate) dt/2
// which is the leapfrog v(n+1) = v(n+1/2) + a(n+1) dt/2 without storing v(n+1/2).
// Periodic axes wrap positions; walls reflect particles that cross them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "physics/density.hpp"
#include "physics/forces.hpp"
#include "sim/diagnostics.hpp"
#include "sim/initial_conditions.hpp"

namespace ksph {

template <int Dim, class K, class Space = Kokkos::DefaultExecutionSpace>
class Simulation {
 public:
  using Particles = ParticleSet<Dim, Space>;

  Simulation(const InitialConditions<Dim>& ic, const PhysicsOptions& opt) : box_(ic.box), opt_(opt) {
    opt_.validate();
    box_.validate();
    load(ic);
    compute_forces();
    accept_new_rates();
  }

  // Continues from a saved state: `ps` holds every attribute of the physics as
  // it was at the end of step `steps` (a snapshot), so nothing is recomputed
  // and the run continues bitwise as if it had never stopped.
  Simulation(Particles ps, const Box<Dim>& box, const PhysicsOptions& opt, double t, long steps,
             double last_dt)
      : box_(box), opt_(opt), ps_(std::move(ps)), t_(t), last_dt_(last_dt), steps_(steps) {
    opt_.validate();
    box_.validate();
    allocate_scratch();
  }

  const Particles& particles() const { return ps_; }
  Particles& particles() { return ps_; }
  const Box<Dim>& box() const { return box_; }
  const PhysicsOptions& options() const { return opt_; }
  double time() const { return t_; }
  long steps() const { return steps_; }
  const DensityReport& last_density_report() const { return density_report_; }
  double last_dt() const { return last_dt_; }

  // The largest stable step (or the fixed step of the seed's method).
  double stable_dt() const {
    if (opt_.fixed_dt > 0.0) return opt_.fixed_dt;
    const auto f = FluidViews<Dim, Space>::from(ps_);
    const double cfl = opt_.cfl, fa = opt_.accel_factor;
    const bool energy = opt_.formulation == Formulation::Energy;
    double dt = std::numeric_limits<double>::max();
    Kokkos::parallel_reduce(
        "ksph::dt", Kokkos::RangePolicy<Space>(0, ps_.size()),
        KOKKOS_LAMBDA(int i, double& m) {
          const double h = f.h(i);
          double d = cfl * h / f.vsig(i);
          double a2 = 0.0;
          for (int k = 0; k < Dim; ++k) a2 += f.a(i, k) * f.a(i, k);
          if (a2 > 0.0) d = math::min(d, fa * math::sqrt(h / math::sqrt(a2)));
          if (energy && f.thermal_rate(i) < 0.0) d = math::min(d, 0.3 * f.u(i) / -f.thermal_rate(i));
          m = math::min(m, d);
        },
        Kokkos::Min<double>(dt));
    return dt;
  }

  // Advances to exactly t_target, shortening the last steps to land on it;
  // calls on_step(*this) after every step.
  template <class OnStep>
  void advance_to(double t_target, OnStep&& on_step) {
    while (t_target - t_ > 1e-14 * std::max(1.0, std::fabs(t_target))) {
      double dt = stable_dt();
      const double left = t_target - t_;
      if (dt >= left)
        dt = left;
      else if (2.0 * dt > left)
        dt = 0.5 * left;
      step(dt);
      on_step(*this);
    }
    t_ = t_target;
  }
  void advance_to(double t_target) {
    advance_to(t_target, [](const Simulation&) {});
  }

  void step(double dt) {
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw std::runtime_error("time step " + std::to_string(dt) + " at t = " + std::to_string(t_) +
                               " is not a positive finite number: the run has become unstable");
    predict(dt);
    compute_forces();
    correct(dt);
    t_ += dt;
    ++steps_;
    last_dt_ = dt;
  }

  Diagnostics diagnostics() const {
    const auto f = FluidViews<Dim, Space>::from(ps_);
    const Eos eos = Eos::from(opt_);
    Diagnostics d;
    d.time = t_;
    d.dt = last_dt_;
    double px = 0, py = 0, pz = 0;
    Kokkos::parallel_reduce(
        "ksph::diag::sums", Kokkos::RangePolicy<Space>(0, ps_.size()),
        KOKKOS_LAMBDA(int i, double& ek, double& eth, double& mass, double& p0, double& p1, double& p2) {
          double v2 = 0.0;
          for (int k = 0; k < Dim; ++k) v2 += f.v(i, k) * f.v(i, k);
          const double m = f.m(i);
          ek += 0.5 * m * v2;
          const double thermal =
              eos.form == Formulation::Energy ? f.u(i) : (eos.form == Formulation::Entropy ? f.A(i) : 0.0);
          eth += m * eos.internal_energy(f.rho(i), thermal);
          mass += m;
          p0 += m * f.v(i, 0);
          if (Dim > 1) p1 += m * f.v(i, Dim > 1 ? 1 : 0);
          if (Dim > 2) p2 += m * f.v(i, Dim > 2 ? 2 : 0);
        },
        d.kinetic, d.thermal, d.mass, px, py, pz);
    d.momentum = {px, py, pz};
    Kokkos::parallel_reduce(
        "ksph::diag::ranges", Kokkos::RangePolicy<Space>(0, ps_.size()),
        KOKKOS_LAMBDA(int i, double& hmin, double& hmax, double& nmin, double& nmax) {
          hmin = math::min(hmin, f.h(i));
          hmax = math::max(hmax, f.h(i));
          nmin = math::min(nmin, f.nnb(i));
          nmax = math::max(nmax, f.nnb(i));
        },
        Kokkos::Min<double>(d.h_min), Kokkos::Max<double>(d.h_max), Kokkos::Min<double>(d.nnb_min),
        Kokkos::Max<double>(d.nnb_max));
    d.h_unconverged = density_report_.unconverged;
    return d;
  }

  // Public for nvcc (no device lambdas in private members); not part of the API.
  void load(const InitialConditions<Dim>& ic) {
    const std::size_t n = ic.size();
    ps_ = Particles(n, opt_.required_fields());
    auto x = Kokkos::create_mirror_view(ps_.position());
    auto v = Kokkos::create_mirror_view(ps_.velocity());
    auto m = Kokkos::create_mirror_view(ps_.mass());
    auto h = Kokkos::create_mirror_view(ps_.scalar(Scalar::SmoothingLength));
    auto id = Kokkos::create_mirror_view(ps_.ids());
    const Eos eos = Eos::from(opt_);
    const bool has_u = ps_.has(Scalar::InternalEnergy), has_A = ps_.has(Scalar::Entropy);
    auto th = Kokkos::create_mirror_view(has_u ? ps_.scalar(Scalar::InternalEnergy)
                                               : (has_A ? ps_.scalar(Scalar::Entropy) : ScalarView<Space>()));
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) x(i, d) = ic.x[i][d], v(i, d) = ic.v[i][d];
      m(i) = ic.m[i];
      h(i) = opt_.smoothing == SmoothingMode::Fixed ? opt_.h_fixed : ic.h[i];
      id(i) = i + 1;
      if (has_u || has_A) th(i) = eos.thermal_from_pressure(ic.rho[i], ic.P[i]);
      if (!(m(i) > 0.0) || !(h(i) > 0.0) || !(ic.rho[i] > 0.0) || ic.P[i] < 0.0)
        throw std::invalid_argument("initial conditions: particle " + std::to_string(i) +
                                    " needs mass, density, smoothing length > 0 and pressure >= 0");
    }
    Kokkos::deep_copy(ps_.position(), x);
    Kokkos::deep_copy(ps_.velocity(), v);
    Kokkos::deep_copy(ps_.mass(), m);
    Kokkos::deep_copy(ps_.scalar(Scalar::SmoothingLength), h);
    Kokkos::deep_copy(ps_.ids(), id);
    if (has_u) Kokkos::deep_copy(ps_.scalar(Scalar::InternalEnergy), th);
    if (has_A) Kokkos::deep_copy(ps_.scalar(Scalar::Entropy), th);
    if (opt_.has_alpha_field()) Kokkos::deep_copy(ps_.scalar(Scalar::ViscosityAlpha), opt_.alpha);
    allocate_scratch();
  }

  void allocate_scratch() {
    a_new_ = VectorView<Dim, Space>("ksph::a_new", ps_.size());
    if (ps_.has(Scalar::ThermalRate)) rate_new_ = ScalarView<Space>("ksph::rate_new", ps_.size());
  }

  void predict(double dt) {
    const auto f = FluidViews<Dim, Space>::from(ps_);
    const DeviceBox<Dim> g(box_);
    const bool thermal = ps_.has(Scalar::ThermalRate), energy = ps_.has(Scalar::InternalEnergy);
    const bool alpha = opt_.has_alpha_field();
    const double amin = opt_.alpha_min, amax = opt_.alpha_max;
    const bool predict_h = opt_.smoothing == SmoothingMode::Adaptive && ps_.has(Scalar::DivV);
    Kokkos::parallel_for(
        "ksph::predict", Kokkos::RangePolicy<Space>(0, ps_.size()), KOKKOS_LAMBDA(int i) {
          for (int d = 0; d < Dim; ++d) {
            double x = f.x(i, d) + (f.v(i, d) + 0.5 * dt * f.a(i, d)) * dt;
            double v = f.v(i, d) + dt * f.a(i, d);
            const double lo = g.lo[d], hi = g.lo[d] + g.extent[d];
            if (g.periodic[d]) {
              x -= g.extent[d] * math::floor((x - lo) / g.extent[d]);
              if (x >= hi || x < lo) x = lo;  // round-off at the faces
            } else if (x < lo || x > hi) {
              // a particle crossing a face is reflected (walls, and open faces too,
              // which have no ghosts but must keep particles inside)
              x = x < lo ? 2.0 * lo - x : 2.0 * hi - x;
              x = math::min(math::max(x, lo), hi);
              v = -v;
              f.a(i, d) = -f.a(i, d);
            }
            f.x(i, d) = x;
            f.v(i, d) = v;
          }
          if (thermal) {
            auto& q = energy ? f.u(i) : f.A(i);
            q += dt * f.thermal_rate(i);
            if (q < 0.0) q = 0.0;
          }
          if (alpha) f.alpha(i) = math::min(amax, math::max(amin, f.alpha(i) + dt * f.alpha_rate(i)));
          // first guess for the h iteration: d ln h / dt = div v / d (from rho h^d = const)
          if (predict_h) f.h(i) *= math::min(1.25, math::max(0.8, 1.0 + dt * f.divv(i) / Dim));
        });
  }

  void correct(double dt) {
    const auto f = FluidViews<Dim, Space>::from(ps_);
    const auto a_new = a_new_;
    const auto rate_new = rate_new_;
    const bool thermal = ps_.has(Scalar::ThermalRate), energy = ps_.has(Scalar::InternalEnergy);
    Kokkos::parallel_for(
        "ksph::correct", Kokkos::RangePolicy<Space>(0, ps_.size()), KOKKOS_LAMBDA(int i) {
          for (int d = 0; d < Dim; ++d) {
            f.v(i, d) += 0.5 * dt * (a_new(i, d) - f.a(i, d));
            f.a(i, d) = a_new(i, d);
          }
          if (thermal) {
            auto& q = energy ? f.u(i) : f.A(i);
            q += 0.5 * dt * (rate_new(i) - f.thermal_rate(i));
            if (q < 0.0) q = 0.0;
            f.thermal_rate(i) = rate_new(i);
          }
        });
  }

  // After the first force evaluation the "old" rates are the new ones.
  void accept_new_rates() {
    Kokkos::deep_copy(ps_.vector(Vector::Acceleration), a_new_);
    if (ps_.has(Scalar::ThermalRate)) Kokkos::deep_copy(ps_.scalar(Scalar::ThermalRate), rate_new_);
  }

  void compute_forces() {
    const std::size_t n = ps_.size();
    const bool adaptive = opt_.smoothing == SmoothingMode::Adaptive;
    double radius = K::radius * max_h() * (adaptive ? 1.05 : 1.0);
    const double radius_limit = max_radius();
    for (int attempt = 0;; ++attempt) {
      radius = std::min(radius, radius_limit);
      cells_.build(make_cell_grid(box_, radius, n), ps_.position(), n);
      // Reordering costs a copy of every attribute: do it once a few per cent
      // of the particles are out of cell order (results do not depend on it).
      const int displaced = cells_.displaced();
      if (displaced > 0 && displaced >= static_cast<int>(0.05 * n)) {
        ps_.reorder(cells_.permutation());
        cells_.mark_reordered();
      } else if (displaced == 0) {
        cells_.mark_reordered();
      }
      density_report_ =
          density_.template solve<K>(ps_, cells_, adaptive, opt_.eta, opt_.h_tolerance, opt_.h_max_iterations,
                                     opt_.needs_velocity_divergence(), opt_.balsara_active());
      if (density_report_.pinned == 0 || radius >= radius_limit || attempt >= 8) break;
      radius *= 1.5;
    }
    update_thermodynamics(ps_, opt_);
    if (opt_.gradient == Gradient::IAD)
      compute_iad<Dim, Space, K>(ps_, cells_, iad_C_, iad_flag_);  // singular tau_i: kernel gradient
    ForcePair<Dim, Space, K> pair{
        {}, FluidViews<Dim, Space>::from(ps_), force_settings(opt_), iad_C_, iad_flag_, a_new_, rate_new_};
    for_each_neighbor("ksph::forces", cells_, ps_.position(), pair);
  }

  // Largest smoothing length (public: nvcc allows no device lambda in a private member).
  double max_h() const {
    double hmax = 0.0;
    const auto h = ps_.scalar(Scalar::SmoothingLength);
    Kokkos::parallel_reduce(
        "ksph::max_h", Kokkos::RangePolicy<Space>(0, ps_.size()),
        KOKKOS_LAMBDA(int i, double& m) { m = math::max(m, h(i)); }, Kokkos::Max<double>(hmax));
    return hmax > 0.0 ? hmax : 1.0;
  }

 private:
  // The search radius may not exceed half a periodic box.
  double max_radius() const {
    double r = std::numeric_limits<double>::max();
    for (int d = 0; d < Dim; ++d)
      if (box_.periodic[d]) r = std::min(r, 0.5 * box_.extent[d]);
    return r;
  }

  Box<Dim> box_;
  PhysicsOptions opt_;
  Particles ps_;
  CellList<Dim, Space> cells_;
  DensitySolver<Dim, Space> density_;
  DensityReport density_report_;
  VectorView<Dim, Space> a_new_;
  ScalarView<Space> rate_new_;
  TensorView<Dim, Space> iad_C_;
  IndexView<Space> iad_flag_;
  double t_ = 0.0, last_dt_ = 0.0;
  long steps_ = 0;
};

}  // namespace ksph
