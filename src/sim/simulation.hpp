#pragma once
// The step loop. Global steps: every particle takes the smallest stable step.
// Individual steps (sim/block_timeline.hpp): each particle its own power-of-two
// fraction of a block, only the particles ending a step get forces and a kick.
// Either way one substep is: drift every particle (sim/leapfrog.hpp), bin and
// reorder, pick the active set, evaluate forces on it (sim/force_recipe.hpp),
// close the active particles' kicks.
// On several MPI ranks (parallel/distribution.hpp) each rank steps the
// particles it owns: after the drift they migrate to their cells' owners, the
// force evaluation adds ghosts within the halo and refreshes them between its
// phases, and the ghosts go again before the kick is closed. Under individual
// steps the block, the next tick and whether the limiter runs are global; a
// due particle wakes its neighbours on its owner's rank, ghosts included, and
// the ghosts' wake levels go back to their owners (Distribution::return_max),
// so every particle is woken as on one rank; a substep gathers only the ghosts
// around the domain cells within a due particle's support (where a particle
// may be active: Distribution::active_region).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "parallel/ghost_sync.hpp"
#include "parallel/work_model.hpp"
#include "sim/block_timeline.hpp"
#include "sim/diagnostics.hpp"
#include "sim/force_recipe.hpp"
#include "sim/leapfrog.hpp"
#include "sim/upload.hpp"

namespace ksph {

// Several ranks: the domains are cut again when one rank holds more than this
// times the mean work (parallel/work_model.hpp).
inline constexpr double kRecutImbalance = 1.1;

// Shapes: the loop shape of each pass (neighbors/neighbor_loop.hpp).
template <int Dim, class K, class Space = Kokkos::DefaultExecutionSpace, class Shapes = DefaultShapes<Space>>
class Simulation {
 public:
  using Particles = ParticleSet<Dim, Space>;

  Simulation(const InitialConditions<Dim>& ic, const PhysicsOptions& opt) : box_(ic.box), opt_(opt) {
    opt_.validate();
    box_.validate();
    ps_ = upload<Dim, Space>(ic, opt_);
    distribute();
    compute_forces();
    accept_new_rates();
    release_ghosts();
  }

  // Starts from particles read elsewhere (a particle file): the attributes of
  // initial conditions (x, v, m, h, the thermal variable, ids) are set.
  struct FromParticles {};
  Simulation(Particles ps, const Box<Dim>& box, const PhysicsOptions& opt, FromParticles)
      : box_(box), opt_(opt), ps_(std::move(ps)) {
    opt_.validate();
    box_.validate();
    distribute();
    compute_forces();
    accept_new_rates();
    release_ghosts();
  }

  // Continues from a saved state: `ps` holds every attribute of the physics as
  // it was at the end of step `steps` (a snapshot, synchronised), so nothing is
  // recomputed and the run continues bitwise as if it had never stopped.
  Simulation(Particles ps, const Box<Dim>& box, const PhysicsOptions& opt, double t, long steps,
             double last_dt)
      : box_(box), opt_(opt), ps_(std::move(ps)), t_(t), last_dt_(last_dt), steps_(steps) {
    opt_.validate();
    box_.validate();
    distribute();
  }

  // This rank's particles (every particle on one rank).
  const Particles& particles() const { return ps_; }
  Particles& particles() { return ps_; }
  const Box<Dim>& box() const { return box_; }
  const PhysicsOptions& options() const { return opt_; }
  // Particles over every rank.
  long global_size() const { return dist_ ? dist_->global_count(ps_) : static_cast<long>(ps_.size()); }
  const Distribution<Dim, Space>* distribution() const { return dist_.get(); }
  double time() const { return t_; }
  long steps() const { return steps_; }
  const DensityReport& last_density_report() const { return forces_.density_report(); }
  double last_dt() const { return last_dt_; }
  bool individual_steps() const { return opt_.individual_steps_active(); }
  // Every particle at the same time (always, under global steps): the state is
  // one a snapshot may hold and a restart continue from.
  bool synchronised() const { return !individual_steps() || timeline_.synchronised(); }
  // Substeps, particle updates (force evaluations) and steps per bin (individual
  // steps); several ranks: every rank's, as of the last gather_step_counts().
  StepCounts step_counts() const { return dist_ ? global_counts_ : timeline_.counts(); }
  // Several ranks: sums the ranks' step counts (every rank calls it).
  void gather_step_counts() {
    if (!dist_) return;
    StepCounts c = timeline_.counts();
    std::vector<long> v{c.updates, c.woken};
    v.insert(v.end(), c.per_bin.begin(), c.per_bin.end());
    dist_->comm().sum(v);
    c.updates = v[0], c.woken = v[1];
    std::copy(v.begin() + 2, v.end(), c.per_bin.begin());
    global_counts_ = c;
  }

  // The largest stable global step (or the fixed step of the seed's method).
  double stable_dt() {
    if (opt_.fixed_dt > 0.0) return opt_.fixed_dt;
    auto scope = times_.time(Phase::Integrate);
    const auto crit = StepCriteria<Dim, Space>::from(ps_, opt_);
    double dt = std::numeric_limits<double>::max();
    Kokkos::parallel_reduce(
        "ksph::dt", Kokkos::RangePolicy<Space>(0, ps_.size()),
        KOKKOS_LAMBDA(int i, double& m) { m = math::min(m, crit(i)); }, Kokkos::Min<double>(dt));
    return dist_ ? dist_->comm().min(dt) : dt;
  }

  // Advances to exactly t_target (synchronised there), shortening the last
  // steps to land on it; calls on_step(*this) after every (sub)step.
  template <class OnStep>
  void advance_to(double t_target, OnStep&& on_step) {
    const double eps = 1e-14 * std::max(1.0, std::fabs(t_target));
    while (t_target - t_ > eps) {
      if (individual_steps()) {
        if (dist_) {  // between blocks: a re-cut moves no particle mid-block
          auto scope = times_.time(Phase::Exchange);
          rebalance();
        }
        {
          auto scope = times_.time(Phase::Integrate);
          timeline_.start_block(ps_, opt_, t_, t_target - t_, dist_ ? &dist_->comm() : nullptr);
        }
        while (!timeline_.synchronised()) {
          substep();
          on_step(*this);
        }
        continue;
      }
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

  // One global step of every particle.
  void step(double dt) {
    check_dt(dt);
    {
      auto scope = times_.time(Phase::Integrate);
      drift(ps_, box_, opt_, dt);
    }
    if (dist_) {
      auto scope = times_.time(Phase::Exchange);
      dist_->migrate(ps_);
      rebalance();
    }
    compute_forces(dt);
    {
      auto scope = times_.time(Phase::Integrate);
      kick(ps_, forces_.a_new(), forces_.rate_new(), evaluated(), SameStep{dt});
    }
    release_ghosts();
    t_ += dt;
    ++steps_;
    last_dt_ = dt;
  }

  // One substep of individual steps: to the end of the shortest step in the block.
  void substep() {
    const Tick next = timeline_.next_tick(ps_, dist_ ? &dist_->comm() : nullptr);
    const double t_next = timeline_.time_of(next);
    const double dt = t_next - t_;
    check_dt(dt);
    {
      auto scope = times_.time(Phase::Integrate);
      drift(ps_, box_, opt_, dt);
    }
    if (dist_) {
      distributed_substep(next);
    } else {
      local_substep(next);
    }
    t_ = t_next;
    ++steps_;
    last_dt_ = dt;
  }

  // Several ranks: each rank's due particles and the ones the limiter wakes
  // (due particles anywhere wake this rank's particles as on one rank).
  void distributed_substep(Tick next) {
    {
      auto scope = times_.time(Phase::Exchange);
      dist_->migrate(ps_);
    }
    using Own = typename BlockTimeline<Dim, Space>::Ownership;
    // ghosts only around the cells where a particle may be active
    ActiveRegion region;
    {
      auto scope = times_.time(Phase::Exchange);
      using Support = typename ForceRecipe<Dim, K, Space, Shapes>::SupportRadius;
      region = dist_->active_region(ps_, timeline_.due_at(ps_, next),
                                    Support{ps_.scalar(Scalar::SmoothingLength)});
      region.rings = opt_.gradient == Gradient::IAD ? 1 : 0;  // C_j of inactive neighbours
    }
    const ActiveSet<Space> active = evaluate_distributed(
        [&](bool first) {
          auto scope = times_.time(Phase::Integrate);
          const Own own{dist_->owned_flags(), dist_->owned_count(), &dist_->comm(), first,
                        [&](const IndexView<Space>& wake) { dist_->return_max(wake); }};
          return timeline_.select_active(ps_, forces_.cells(), K::radius, next, opt_.limiter_gap(), own);
        },
        [&] { return timeline_.step_taken(ps_, next); }, &region);
    {
      auto scope = times_.time(Phase::Integrate);
      kick(ps_, forces_.a_new(), forces_.rate_new(), active, timeline_.step_taken(ps_, next));
      timeline_.assign_bins(ps_, opt_, next, opt_.step_limiter);
    }
    release_ghosts();
  }

  void local_substep(Tick next) {
    forces_.bin(ps_, box_, opt_, times_);
    const ActiveSet<Space>* active;
    {
      auto scope = times_.time(Phase::Integrate);
      active = &timeline_.select_active(ps_, forces_.cells(), K::radius, next, opt_.limiter_gap());
    }
    forces_.evaluate(ps_, box_, opt_, times_, *active, timeline_.step_taken(ps_, next));
    {
      auto scope = times_.time(Phase::Integrate);
      kick(ps_, forces_.a_new(), forces_.rate_new(), *active, timeline_.step_taken(ps_, next));
      timeline_.assign_bins(ps_, opt_, next, opt_.step_limiter);
    }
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
    if (dist_) {
      const Comm& c = dist_->comm();
      d.kinetic = c.sum(d.kinetic), d.thermal = c.sum(d.thermal), d.mass = c.sum(d.mass);
      px = c.sum(px), py = c.sum(py), pz = c.sum(pz);
    }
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
    d.h_unconverged = forces_.density_report().unconverged;
    if (dist_) {
      const Comm& c = dist_->comm();
      d.h_min = c.min(d.h_min), d.h_max = c.max(d.h_max), d.nnb_min = c.min(d.nnb_min),
      d.nnb_max = c.max(d.nnb_max);
      d.h_unconverged = static_cast<int>(c.sum(static_cast<long>(d.h_unconverged)));
    }
    return d;
  }

  // After the first force evaluation the "old" rates are the new ones.
  void accept_new_rates() {
    const std::pair<std::size_t, std::size_t> all(0, ps_.size());
    Kokkos::deep_copy(Kokkos::subview(ps_.vector(Vector::Acceleration), all, Kokkos::ALL),
                      Kokkos::subview(forces_.a_new(), all, Kokkos::ALL));
    if (ps_.has(Scalar::ThermalRate))
      Kokkos::deep_copy(Kokkos::subview(ps_.scalar(Scalar::ThermalRate), all),
                        Kokkos::subview(forces_.rate_new(), all));
  }

  // Forces on every particle at the current state, `since` after the last evaluation (0: the first).
  // On several ranks the ghosts stay until release_ghosts().
  void compute_forces(double since = 0.0) {
    if (dist_) return compute_forces_distributed(since);
    forces_.bin(ps_, box_, opt_, times_);
    forces_.evaluate(ps_, box_, opt_, times_, ActiveSet<Space>::all(static_cast<int>(ps_.size())),
                     SameStep{since});
  }

  // The particles the last evaluation gave forces (this rank's own).
  ActiveSet<Space> evaluated() const {
    return dist_ ? dist_->owned() : ActiveSet<Space>::all(static_cast<int>(ps_.size()));
  }
  void release_ghosts() {
    if (!dist_) return;
    auto scope = times_.time(Phase::Exchange);
    dist_->drop_ghosts(ps_);
  }

  // Slabs of the last half-shell force pass (0: it ran gather-style).
  int force_slabs() const { return forces_.force_slabs(); }
  // The SPHENIX switch's Laplacian of u and neighbours' largest alpha, from the last force pass.
  const ConductivityScratch<Space>& conductivity_sums() const { return forces_.conductivity_sums(); }

  // Time per phase, and the density iterations over all force evaluations.
  PhaseTimes& times() { return times_; }
  const PhaseTimes& times() const { return times_; }
  double mean_density_iterations() const {
    return forces_.evaluations() ? static_cast<double>(forces_.density_iterations()) / forces_.evaluations()
                                 : 0.0;
  }
  // Density passes counted in particles (all particles = 1 per evaluation).
  double mean_density_visits() const {
    return forces_.evaluations()
               ? static_cast<double>(forces_.density_visits()) / (forces_.evaluations() * ps_.size())
               : 0.0;
  }
  // Bytes the run holds per particle beyond the attributes: cell list, force factors, IAD, bins.
  std::size_t scratch_bytes_per_particle() const {
    return forces_.scratch_bytes_per_particle(ps_, opt_) +
           (individual_steps() ? timeline_.bytes_per_particle() : 0);
  }
  std::pair<CandidateStats, CandidateStats> candidate_stats() { return forces_.candidate_stats(ps_); }

 private:
  // Several ranks: each keeps the particles of its domain cells.
  void distribute() {
    const Comm& comm = Comm::world();
    if (!comm.distributed()) return;
    dist_ = std::make_unique<Distribution<Dim, Space>>(comm, box_);
    auto scope = times_.time(Phase::Exchange);
    dist_->keep_owned(ps_);
  }

  // Ghosts within the halo, bin, evaluate; a halo that the new h outgrew is
  // widened and the evaluation repeated from the same state. select(first):
  // the active particles (after the bin); elapsed(): their time since their
  // last evaluation (made after the ghosts arrived: the Views may have grown).
  // region: the ghosts of an individual-step substep (Distribution::add_ghosts).
  template <class Select, class MakeElapsed>
  ActiveSet<Space> evaluate_distributed(const Select& select, const MakeElapsed& elapsed,
                                        const ActiveRegion* region = nullptr) {
    const Comm& comm = dist_->comm();
    const double sum_log = detail::log_sum(ps_.scalar(Scalar::SmoothingLength), static_cast<int>(ps_.size()));
    const long n_total = comm.sum(static_cast<long>(ps_.size()));
    const CellGrid<Dim> grid = force_cell_grid<Dim, K, Space>(
        box_, typical_h_from(comm.sum(sum_log), n_total), static_cast<std::size_t>(n_total), opt_);
    using Support = typename ForceRecipe<Dim, K, Space, Shapes>::SupportRadius;
    std::vector<double> support, widths, needed;  // per domain cell
    IndexView<Space> cells;                       // per owned particle, until the first gathering
    {
      auto scope = times_.time(Phase::Exchange);
      support = dist_->largest_support(ps_, ActiveSet<Space>::all(static_cast<int>(ps_.size())),
                                       Support{ps_.scalar(Scalar::SmoothingLength)}, &cells);
      widths = halo_widths(*dist_, support, 1.1, grid.width);
    }
    for (bool first = true;; first = false) {
      {
        auto scope = times_.time(Phase::Exchange);
        const FieldSet sent = ghost_record_fields();
        dist_->add_ghosts(ps_, widths, region, &sent, first ? &cells : nullptr, &grid);
      }
      forces_.bin(ps_, box_, opt_, times_, &grid);
      dist_->locate(forces_.cells().permutation());
      const ActiveSet<Space> active = select(first);
      // the half shell over all when more than half of all particles are active, as on one rank
      const bool over_all = 2 * comm.sum(static_cast<long>(active.count)) > n_total;
      if (!h_before_.extent(0) || h_before_.extent(0) < ps_.size())
        h_before_ = ScalarView<Space>("ksph::dist::h_before", ps_.capacity());
      const std::pair<std::size_t, std::size_t> all(0, ps_.size());
      const auto hs = ps_.scalar(Scalar::SmoothingLength);
      Kokkos::deep_copy(Kokkos::subview(h_before_, all), Kokkos::subview(hs, all));
      const GhostSync<Dim, Space> sync{dist_.get(), K::radius, &support, &widths,
                                       grid.width,  &needed,   over_all};
      if (forces_.evaluate(ps_, box_, opt_, times_, active, elapsed(), sync)) return active;
      Kokkos::deep_copy(Kokkos::subview(hs, all), Kokkos::subview(h_before_, all));
      release_ghosts();
      for (std::size_t c = 0; c < widths.size(); ++c) widths[c] = std::max(widths[c], 1.1 * needed[c]);
      ++halo_retries_;
    }
  }
  // A new cut when one rank holds too much of the work (every particle in its owner's cells).
  void rebalance() {
    if (individual_steps()) particle_work(ps_, dist_->comm(), work_);
    dist_->rebalance(ps_, kRecutImbalance, individual_steps() ? work_ : Kokkos::View<double*, Space>());
  }
  void compute_forces_distributed(double since) {
    evaluate_distributed([&](bool) { return dist_->owned(); }, [&] { return SameStep{since}; });
  }

 public:
  // Evaluations repeated because h outgrew the halo (several ranks).
  long halo_retries() const { return halo_retries_; }

 private:
  void check_dt(double dt) const {
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw std::runtime_error("time step " + std::to_string(dt) + " at t = " + std::to_string(t_) +
                               " is not a positive finite number: the run has become unstable");
  }

  Box<Dim> box_;
  PhysicsOptions opt_;
  Particles ps_;
  ForceRecipe<Dim, K, Space, Shapes> forces_;
  std::unique_ptr<Distribution<Dim, Space>> dist_;
  StepCounts global_counts_;
  ScalarView<Space> h_before_;
  long halo_retries_ = 0;
  Kokkos::View<double*, Space> work_;  // each particle's work, for the domain cuts
  BlockTimeline<Dim, Space> timeline_;
  double t_ = 0.0, last_dt_ = 0.0;
  long steps_ = 0;
  PhaseTimes times_;
};

}  // namespace ksph
