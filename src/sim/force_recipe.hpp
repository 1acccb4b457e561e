#pragma once
// The force recipe: what one force evaluation runs, in order, over the active
// particles: bin + reorder into cell order, density and h, IAD matrices, the
// EOS, the viscosity switch, per-particle force factors, the force pairs'
// reach, the force pass, the conductivity switch (from the force pass's sums). It owns the
// scratch of those passes (cell list, density solver, a_new, rates, IAD,
// factors). The active set is the seam: every particle under global steps, the
// particles ending a step under individual ones (and, with MPI, the owned ones).
#include <algorithm>
#include <cmath>
#include <utility>

#include "neighbors/candidate_stats.hpp"
#include "neighbors/far_reach.hpp"
#include "physics/conductivity_switch.hpp"
#include "physics/force_scheme.hpp"
#include "physics/viscosity_switch.hpp"
#include "sim/phase_times.hpp"

namespace ksph {

// What a force evaluation tells other ranks' ghosts between its phases
// (parallel/ghost_sync.hpp); on one rank, nothing.
struct NoGhosts {
  // Several ranks: the density pass reports each solved particle's largest h searched,
  // and the half shell skips the pairs of two ghosts.
  static constexpr bool distributed = false;
  template <class P, class A, class R>
  bool density_done(const P&, const A&, const R&) const {
    return true;  // false: h outgrew the halo, the evaluation stops there
  }
  template <class P, class M>
  void iad_done(const P&, const M&) const {}
  template <class P>
  void switch_done(const P&) const {}
  // Whether the half shell runs over every particle (its inactive results
  // unused): beyond half the particles active it is cheaper than gathering.
  bool half_shell_over_all(int active, int n) const { return 2 * active > n; }
  // A maximum over every rank (nullptr: this rank holds every particle).
  static constexpr double (*global_max)(double) = nullptr;
};

// Particles in a row of candidates (coarse cells across, the support's
// diameter along x) at which the CPU loops ran fastest: wider cells fill the
// vector units and walk fewer rows, narrower ones waste fewer candidates. The
// same count fits the 3D blast (cubic spline, 48 neighbours: cells 1.6x the
// support) and the 3D box (Wendland C4, 100: 1.1x); perf/README.md, "Coarse
// cells by the row's particles". In 1D a row is the whole axis: cells follow the support.
template <int Dim>
inline constexpr double kRowParticles = Dim == 3 ? 55.0 : 32.0;
// A lattice's spacing can put the width (R or the widened one) on an exact
// fraction of the box, where the round-off between one rank's and several
// ranks' typical h would pick different cell counts (floor(extent / width));
// the pad keeps it off the edge.
inline constexpr double kCellWidthPad = 1.0 + 1e-9;

namespace detail {
// Sum of ln h over the first n particles (a free function: nvcc forbids
// extended lambdas in private member functions).
template <class View>
double log_sum(const View& h, int n) {
  using Space = typename View::execution_space;
  double s = 0.0;
  Kokkos::parallel_reduce(
      "ksph::log_h", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, double& v) { v += math::log(static_cast<double>(h(i))); }, s);
  return s;
}
}  // namespace detail

// The typical h, the geometric mean, from the sum of ln h over n particles (on
// several ranks: every rank's sum and count, so that every rank gets one grid);
// 1 where there is no particle or h is not a positive finite number.
inline double typical_h_from(double sum_log, long n) {
  const double g = std::exp(sum_log / static_cast<double>(std::max(1L, n)));
  return std::isfinite(g) && g > 0.0 ? g : 1.0;
}

// The cell grid of a bin: coarse cells at least the typical support R wide and,
// on CPUs with adaptive h (h = eta * spacing), wide enough that a row holds
// about kRowParticles particles; capped near the particle count. The inputs
// are global on several ranks, so every rank has one grid. (GPUs keep R: not
// measured there.)
template <int Dim, class K, class Space>
CellGrid<Dim> force_cell_grid(const Box<Dim>& box, double typical_h, std::size_t n_total,
                              const PhysicsOptions& opt) {
  const double R = K::radius * typical_h;
  double width = R;
  if constexpr (Dim > 1) {
    if (is_host_space<Space> && opt.smoothing == SmoothingMode::Adaptive) {
      const double volume = std::pow(typical_h / opt.eta, Dim);  // per particle
      width = std::max(R, std::pow(kRowParticles<Dim> * volume / (2.0 * R), 1.0 / (Dim - 1)));
    }
  }
  return make_cell_grid(box, std::min(kCellWidthPad * width, max_search_radius(box)), n_total);
}

template <int Dim, class K, class Space, class Shapes>
class ForceRecipe {
 public:
  using Particles = ParticleSet<Dim, Space>;

  // Cell list for the current positions; particles move into cell order.
  // grid: force_cell_grid of the run's typical h and particle count (none: this set's).
  void bin(Particles& ps, const Box<Dim>& box, const PhysicsOptions& opt, PhaseTimes& times,
           const CellGrid<Dim>* grid = nullptr) {
    auto scope = times.time(Phase::Bin);
    const std::size_t n = ps.size();
    // Particles with other h than the typical one search their own radius.
    cells_.build(grid ? *grid : force_cell_grid<Dim, K, Space>(box, typical_h(ps), n, opt), ps.position(), n,
                 ps.ids());
    // Every loop sweeps slot ranges, so the particles move into cell order
    // whenever one of them left it (a copy of each attribute in the slots that change).
    const int moved = cells_.displaced();
    if (moved > 0) ps.reorder(cells_.permutation(), cells_.moved(), moved);
    cells_.mark_reordered();
  }

  // Density and h, EOS, the viscosity switch, IAD, force factors and forces of
  // the active particles (after bin()). Inactive particles are read as they
  // are (predicted). elapsed(i): the time since i's last evaluation (0: none).
  // Returns false when ghosts.density_done() stopped it (h outgrew the halo).
  template <class Elapsed, class Ghosts = NoGhosts>
  bool evaluate(Particles& ps, const Box<Dim>& box, const PhysicsOptions& opt, PhaseTimes& times,
                const ActiveSet<Space>& active, const Elapsed& elapsed, const Ghosts& ghosts = Ghosts{}) {
    const std::size_t n = ps.size();
    allocate(ps);
    const bool all = active.count == static_cast<int>(n) && active.list.extent(0) == 0;
    if (switch_needs_history(opt)) keep_divv_history(ps, active, divv_before_);
    {
      auto scope = times.time(Phase::Density);
      density_.track_swept_h(Ghosts::distributed);
      with_density_scheme(opt, [&](auto d) {
        using D = decltype(d);
        density_report_ = density_.template solve<K, D::div, D::curl, Shapes::density>(
            ps, cells_, opt.smoothing == SmoothingMode::Adaptive, opt.eta, opt.h_tolerance,
            opt.h_max_iterations, max_search_radius(box) / K::radius, all ? nullptr : &active);
      });
      density_iterations_ += density_report_.iterations;
      density_visits_ += density_report_.particle_visits;
      ++evaluations_;
      if (!ghosts.density_done(ps, active, density_.swept_h())) {
        // evaluated again from the same state: a switch's history is the div v this pass overwrote
        if (switch_needs_history(opt)) restore_divv_history(ps, active, divv_before_);
        return false;
      }
    }
    if (opt.gradient == Gradient::IAD) {
      // every particle: C_j of an inactive neighbour moves with its neighbours
      auto scope = times.time(Phase::Iad);
      compute_iad<Dim, Space, K, Shapes::density>(ps, cells_, iad_);  // singular tau_i: kernel gradient
      ghosts.iad_done(ps, iad_);
    }
    auto scope = times.time(Phase::Force);
    update_thermodynamics(ps, opt);
    update_viscosity_switch(ps, opt, K::radius, active, elapsed, divv_before_);
    ghosts.switch_done(ps);
    prepare_forces(ps, opt, factors_);
    // The half shell runs every pair once, so every particle; a subset gathers,
    // at about twice the cost per particle: beyond half the particles active
    // the half shell over all is cheaper (the inactive results go unused).
    // (A half shell over a subset's pairs measured slower still: every
    // inactive particle walks its windows to find the active ones.)
    const bool half_shell = Shapes::force == LoopShape::HalfShell &&
                            ghosts.half_shell_over_all(active.count, static_cast<int>(n));
    const ActiveSet<Space> pass = half_shell ? ActiveSet<Space>::all(static_cast<int>(n)) : active;
    pair_scratch_.global_max = Ghosts::global_max;
    // force pairs count within either support: each particle's search radius
    force_reach(ps, pass, half_shell);
    if constexpr (Ghosts::distributed)
      pair_scratch_.owned_before = ghosts.owned_before();
    else
      pair_scratch_.owned_before = IndexView<Space>();
    if (opt.conductivity_switch_active()) conductivity_.allocate(padded(ps.capacity()));
    with_force_scheme(opt, [&](auto scheme) { force_pass<decltype(scheme)>(ps, opt, pass, half_shell); });
    // alpha_D for the active particles' next evaluation (ghosts take it from their owners then)
    update_conductivity_switch<K>(ps, opt, active, elapsed, conductivity_);
    return true;
  }

  // search_(i): the largest support that reaches particle i (its own included);
  // for a half shell over every particle, of the particles ahead of i only.
  void force_reach(const Particles& ps, const ActiveSet<Space>& pass, bool half_shell = false) {
    const auto h = ps.scalar(Scalar::SmoothingLength);
    if (search_.extent(0) < padded(ps.capacity()))
      search_ = ScalarView<Space>("ksph::force::search", padded(ps.capacity()));
    reach_.build(cells_, SupportRadius{h});
    if constexpr (Shapes::force == LoopShape::HalfShell) {
      if (half_shell) {
        far_reach_ahead(cells_, ps.position(), h, K::radius, reach_, pass.count, search_);
        if (plan_half_shell_slabs(pass.count) > 0) return;  // else it gathers: every j's reach counts
      }
    }
    far_reach<Shapes::density>(cells_, ps.position(), h, K::radius, reach_, pass, search_);
  }

  // The slabs of the half shell over n particles with today's search radii
  // (detail::run_half_shell's rule and inputs; 0: it gathers), handed to that
  // pass so that it does not work them out again.
  int plan_half_shell_slabs(int n) {
    const auto search = search_;
    double R_max = 0.0;
    Kokkos::parallel_reduce(
        "ksph::force::search_max", Kokkos::RangePolicy<Space>(0, n),
        KOKKOS_LAMBDA(int i, double& m) { m = math::max(m, static_cast<double>(search(i))); },
        Kokkos::Max<double>(R_max));
    if (pair_scratch_.global_max) R_max = pair_scratch_.global_max(R_max);
    pair_scratch_.planned_slabs = detail::half_shell_slabs(cells_.grid(), R_max);
    return pair_scratch_.planned_slabs;
  }

  template <class Scheme>
  void force_pass(const Particles& ps, const PhysicsOptions& opt, const ActiveSet<Space>& pass,
                  bool half_shell) {
    using Eval =
        ForceEval<Dim, Space, K, typename Scheme::visc, Scheme::cond, Scheme::iad, Scheme::cond_switch>;
    const auto switch_alpha = opt.has_alpha_field() ? ps.scalar(Scalar::ViscosityAlpha) : factors_.alpha;
    const Eval ev{FluidViews<Dim, Space>::from(ps),
                  factors_,
                  iad_,
                  search_,
                  force_settings(opt),
                  a_new_,
                  rate_new_,
                  Scheme::cond_switch ? switch_alpha : ScalarView<Space>(),
                  conductivity_.lap_u,
                  conductivity_.alpha_ngb};
    if constexpr (Shapes::force == LoopShape::HalfShell) {
      if (half_shell)
        for_each_neighbor<LoopShape::HalfShell>("ksph::forces", cells_, ps.position(), ev, pass,
                                                &pair_scratch_);
      else
        for_each_neighbor<LoopShape::Windows>("ksph::forces", cells_, ps.position(), ev, pass);
    } else {
      for_each_neighbor<Shapes::force>("ksph::forces", cells_, ps.position(), ev, pass, &pair_scratch_);
    }
  }

  // Scratch per particle is sized to the particles' capacity: reallocated only
  // when their Views are, not whenever the ghosts outnumber the last gathering's.
  void allocate(const Particles& ps) {
    if (a_new_.extent(0) >= padded(ps.capacity())) return;
    a_new_ = VectorView<Dim, Space>("ksph::a_new", padded(ps.capacity()));
    if (ps.has(Scalar::ThermalRate)) rate_new_ = ScalarView<Space>("ksph::rate_new", padded(ps.capacity()));
  }

  const CellList<Dim, Space>& cells() const { return cells_; }
  const VectorView<Dim, Space>& a_new() const { return a_new_; }
  const ScalarView<Space>& rate_new() const { return rate_new_; }
  const DensityReport& density_report() const { return density_report_; }
  // The conductivity switch's inputs from the last force pass (slots in cell order).
  const ConductivityScratch<Space>& conductivity_sums() const { return conductivity_; }
  int force_slabs() const { return pair_scratch_.slabs; }
  long evaluations() const { return evaluations_; }
  long density_iterations() const { return density_iterations_; }
  long density_visits() const { return density_visits_; }

  // Bytes per particle beyond the attributes: cell list, force factors, IAD.
  std::size_t scratch_bytes_per_particle(const Particles& ps, const PhysicsOptions& opt) const {
    const std::size_t n = std::max<std::size_t>(1, ps.size());
    std::size_t b = factors_.bytes_per_particle() + sizeof(Real) * (Dim + (rate_new_.extent(0) ? 1 : 0));
    b += 2 * sizeof(int);                                                 // density state and active list
    b += sizeof(Real);                                                    // force search radius
    if (switch_needs_history(opt)) b += sizeof(Real);                     // div v before the pass
    if (opt.conductivity_switch_active()) b += 2 * sizeof(Real);          // lap u, neighbours' alpha
    if (opt.smoothing == SmoothingMode::Adaptive) b += 2 * sizeof(Real);  // Newton bracket
    b += 3 * sizeof(int) + sizeof(double);  // cell index, permutation, moved slots, reorder buffer
    b += (3 * sizeof(int) * static_cast<std::size_t>(cells_.cell_count()) + n - 1) / n;  // cell counts
    if (opt.gradient == Gradient::IAD) b += sizeof(Real) * (Dim * Dim + 1);
    b += sizeof(Real) * pair_scratch_.sums.extent(1);  // half-shell sums without a place of their own
    return b;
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
    ScalarView<Space> h, search;
    KOKKOS_INLINE_FUNCTION double operator()(int i) const { return static_cast<double>(search(i)); }
    KOKKOS_INLINE_FUNCTION bool operator()(int i, int j, double r2) const {
      const double R = K::radius * static_cast<double>(math::max(h(i), h(j)));
      return r2 < R * R;
    }
  };
  // (the force's search radius of every particle, as a pass over all would have it)
  std::pair<CandidateStats, CandidateStats> candidate_stats(const Particles& ps) {
    const auto h = ps.scalar(Scalar::SmoothingLength);
    force_reach(ps, ActiveSet<Space>::all(static_cast<int>(ps.size())));
    const DensityReachOf dens{h};
    const ForceReachOf force{h, search_};
    const int stride = ps.size() > 100000 ? 16 : 1;  // a sample is enough for a ratio
    return {ksph::candidate_stats(cells_, ps.position(), dens, dens, stride),
            ksph::candidate_stats(cells_, ps.position(), force, force, stride)};
  }

  // Geometric mean of h: the cell width that suits most particles.
  static double typical_h(const Particles& ps) {
    const int n = static_cast<int>(ps.size());
    return typical_h_from(detail::log_sum(ps.scalar(Scalar::SmoothingLength), n), n);
  }

 private:
  CellList<Dim, Space> cells_;
  DensitySolver<Dim, Space> density_;
  DensityReport density_report_;
  VectorView<Dim, Space> a_new_;
  ScalarView<Space> rate_new_;
  IadMatrices<Dim, Space> iad_;
  ForceFactors<Dim, Space> factors_;
  ReachMap<Dim, Space> reach_;
  ScalarView<Space> search_, divv_before_;
  ConductivityScratch<Space> conductivity_;
  PairScratch<Space> pair_scratch_;
  long density_iterations_ = 0, density_visits_ = 0, evaluations_ = 0;
};

}  // namespace ksph
