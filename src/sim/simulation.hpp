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
#include <utility>

#include "neighbors/candidate_stats.hpp"
#include "physics/force_scheme.hpp"
#include "sim/diagnostics.hpp"
#include "sim/initial_conditions.hpp"
#include "sim/phase_times.hpp"

namespace ksph {

// Shapes: the loop shape of each pass (neighbors/neighbor_loop.hpp).
template <int Dim, class K, class Space = Kokkos::DefaultExecutionSpace, class Shapes = DefaultShapes<Space>>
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
  double stable_dt() {
    if (opt_.fixed_dt > 0.0) return opt_.fixed_dt;
    auto scope = times_.time(Phase::Integrate);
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
    {
      auto scope = times_.time(Phase::Integrate);
      predict(dt);
    }
    compute_forces();
    {
      auto scope = times_.time(Phase::Integrate);
      correct(dt);
    }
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
          const double h = f.h(i), nb = f.nnb(i);
          hmin = math::min(hmin, h);
          hmax = math::max(hmax, h);
          nmin = math::min(nmin, nb);
          nmax = math::max(nmax, nb);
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
    a_new_ = VectorView<Dim, Space>("ksph::a_new", padded(ps_.size()));
    if (ps_.has(Scalar::ThermalRate)) rate_new_ = ScalarView<Space>("ksph::rate_new", padded(ps_.size()));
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

  // Bin + reorder, density and h, EOS, IAD, per-particle force factors, forces.
  void compute_forces() {
    const std::size_t n = ps_.size();
    const bool adaptive = opt_.smoothing == SmoothingMode::Adaptive;
    const double radius_limit = max_search_radius(box_);
    {
      auto scope = times_.time(Phase::Bin);
      // Cells follow the typical support; particles with other h search their own radius.
      cells_.build(make_cell_grid(box_, std::min(K::radius * typical_h(), radius_limit), n), ps_.position(),
                   n);
      // Every loop sweeps slot ranges, so the particles move into cell order
      // whenever one of them left it (a copy of each attribute, a few per cent of a step).
      if (cells_.displaced() > 0) ps_.reorder(cells_.permutation());
      cells_.mark_reordered();
    }
    {
      auto scope = times_.time(Phase::Density);
      with_density_scheme(opt_, [&](auto d) {
        using D = decltype(d);
        density_report_ = density_.template solve<K, D::div, D::curl, Shapes::density>(
            ps_, cells_, adaptive, opt_.eta, opt_.h_tolerance, opt_.h_max_iterations,
            radius_limit / K::radius);
      });
      density_iterations_ += density_report_.iterations;
      density_visits_ += density_report_.particle_visits;
      ++force_evaluations_;
    }
    if (opt_.gradient == Gradient::IAD) {
      auto scope = times_.time(Phase::Iad);
      compute_iad<Dim, Space, K, Shapes::density>(ps_, cells_, iad_);  // singular tau_i: kernel gradient
    }
    auto scope = times_.time(Phase::Force);
    update_thermodynamics(ps_, opt_);
    prepare_forces(ps_, opt_, factors_);
    reach_.build(cells_, SupportRadius{ps_.scalar(Scalar::SmoothingLength)});
    with_force_scheme(opt_, [&](auto scheme) { force_pass<decltype(scheme)>(); });
  }

  // Slabs of the last half-shell force pass (0: it ran gather-style).
  int force_slabs() const { return pair_scratch_.slabs; }

  // Time per phase, and the density iterations over all force evaluations.
  PhaseTimes& times() { return times_; }
  const PhaseTimes& times() const { return times_; }
  double mean_density_iterations() const {
    return force_evaluations_ ? static_cast<double>(density_iterations_) / force_evaluations_ : 0.0;
  }
  // Density passes counted in particles (all particles = 1 per evaluation).
  double mean_density_visits() const {
    return force_evaluations_ ? static_cast<double>(density_visits_) / (force_evaluations_ * ps_.size())
                              : 0.0;
  }
  // Bytes the run holds per particle beyond the attributes: cell list, force factors, IAD.
  std::size_t scratch_bytes_per_particle() const {
    const std::size_t n = std::max<std::size_t>(1, ps_.size());
    std::size_t b = factors_.bytes_per_particle() + sizeof(Real) * (Dim + (rate_new_.extent(0) ? 1 : 0));
    b += 2 * sizeof(int);                                                  // density state and active list
    if (opt_.smoothing == SmoothingMode::Adaptive) b += 2 * sizeof(Real);  // Newton bracket
    b += 2 * sizeof(int) + sizeof(double);  // cell index, permutation, reorder buffer
    b += (3 * sizeof(int) * static_cast<std::size_t>(cells_.cell_count()) + n - 1) / n;  // cell counts
    if (opt_.gradient == Gradient::IAD) b += sizeof(Real) * (Dim * Dim + 1);
    b += sizeof(Real) * pair_scratch_.sums.extent(1);  // half-shell sums without a place of their own
    return b;
  }

  template <class Scheme>
  void force_pass() {
    using Eval = ForceEval<Dim, Space, K, typename Scheme::visc, Scheme::cond, Scheme::iad>;
    const Eval ev{FluidViews<Dim, Space>::from(ps_),
                  factors_,
                  iad_,
                  reach_.lookup(),
                  force_settings(opt_),
                  a_new_,
                  rate_new_};
    for_each_neighbor<Shapes::force>("ksph::forces", cells_, ps_.position(), ev,
                                     ActiveSet<Space>::all(static_cast<int>(ps_.size())), &pair_scratch_);
  }

  // Kernel support of each particle (the reach of its force pairs).
  struct SupportRadius {
    ScalarView<Space> h;
    KOKKOS_INLINE_FUNCTION double operator()(int i) const { return K::radius * static_cast<double>(h(i)); }
  };

  // Candidates per neighbour of the last density and force passes (a diagnostic pass).
  struct DensityReachOf {
    ScalarView<Space> h;
    KOKKOS_INLINE_FUNCTION double operator()(int i) const { return K::radius * static_cast<double>(h(i)); }
    KOKKOS_INLINE_FUNCTION bool operator()(int i, int, double r2) const {
      const double R = K::radius * static_cast<double>(h(i));
      return r2 < R * R;
    }
  };
  struct ForceReachOf {
    ScalarView<Space> h;
    CoordView<Dim, Space> x;
    typename ReachMap<Dim, Space>::Lookup reach;
    KOKKOS_INLINE_FUNCTION double operator()(int i) const {
      double xi[Dim];
      for (int d = 0; d < Dim; ++d) xi[d] = x(i, d);
      return math::max(K::radius * static_cast<double>(h(i)), reach(xi));
    }
    KOKKOS_INLINE_FUNCTION bool operator()(int i, int j, double r2) const {
      const double R = K::radius * static_cast<double>(math::max(h(i), h(j)));
      return r2 < R * R;
    }
  };
  std::pair<CandidateStats, CandidateStats> candidate_stats() const {
    const auto h = ps_.scalar(Scalar::SmoothingLength);
    const DensityReachOf dens{h};
    const ForceReachOf force{h, ps_.position(), reach_.lookup()};
    const int stride = ps_.size() > 100000 ? 16 : 1;  // a sample is enough for a ratio
    return {ksph::candidate_stats(cells_, ps_.position(), dens, dens, stride),
            ksph::candidate_stats(cells_, ps_.position(), force, force, stride)};
  }

  // Geometric mean of h: the cell width that suits most particles.
  double typical_h() const {
    double sum_log = 0.0;
    const auto h = ps_.scalar(Scalar::SmoothingLength);
    Kokkos::parallel_reduce(
        "ksph::typical_h", Kokkos::RangePolicy<Space>(0, ps_.size()),
        KOKKOS_LAMBDA(int i, double& s) { s += math::log(static_cast<double>(h(i))); }, sum_log);
    const double g = std::exp(sum_log / std::max<std::size_t>(1, ps_.size()));
    return std::isfinite(g) && g > 0.0 ? g : 1.0;
  }

 private:
  Box<Dim> box_;
  PhysicsOptions opt_;
  Particles ps_;
  CellList<Dim, Space> cells_;
  DensitySolver<Dim, Space> density_;
  DensityReport density_report_;
  VectorView<Dim, Space> a_new_;
  ScalarView<Space> rate_new_;
  IadMatrices<Dim, Space> iad_;
  ForceFactors<Dim, Space> factors_;
  ReachMap<Dim, Space> reach_;
  PairScratch<Space> pair_scratch_;
  double t_ = 0.0, last_dt_ = 0.0;
  long steps_ = 0;
  PhaseTimes times_;
  long density_iterations_ = 0, density_visits_ = 0, force_evaluations_ = 0;
};

}  // namespace ksph
