#pragma once
// One dimension's run: initial conditions -> the step loop with snapshots,
// diagnostics, progress and summary. Compiled once per dimension
// (src/app/run_<d>d.cpp), so the three instantiations build in parallel.
#include <sys/resource.h>

#include <optional>
#include <sstream>

#include "app/run_scene.hpp"
#include "io/diagnostics_csv.hpp"
#include "io/initial_file.hpp"
#include "io/json_writer.hpp"
#include "io/progress.hpp"
#include "io/snapshot.hpp"
#include "io/xdmf.hpp"
#include "parallel/gather.hpp"
#include "sim/last_good_state.hpp"
#include "sim/simulation.hpp"
#include "sim/state_check.hpp"

namespace ksph {

// What a run starts from: a generator's initial conditions, or the particles
// a loader kind read (ic then holds only the box).
template <int Dim>
struct StartState {
  InitialConditions<Dim> ic;
  ParticleSet<Dim> particles;
  bool loaded = false;
  UnitAttributes units;
  const Box<Dim>& box() const { return ic.box; }
  std::size_t size() const { return loaded ? particles.size() : ic.size(); }
};

// Peak resident memory of the process (Linux: ru_maxrss is in KiB).
inline long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<long>(u.ru_maxrss) * 1024;
}

// "%.6g" of a number, for messages.
inline std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The run's settings and cost so far; the caller adds the status, the
// conservation and the errors. `healthy`: the state passed its check, so the
// candidate statistics (a pass over the cell list) may run; n: the particles over every rank.
template <class Sim>
JsonObject run_summary(const Scene& scene, const RunRequest& req, Sim& s, const LastGoodState& last_good,
                       double wall, long steps, bool healthy, long n) {
  JsonObject j;
  j.add("scene", scene.name);
  j.add("kind", scene.kind);
  j.add("scene_file", req.scene_path.empty() ? std::string("(built-in)") : req.scene_path);
  j.add("dimension", Sim::Particles::dim);
  j.add("particles", n);
  j.add("ranks", Comm::world().size());
  j.add("snapshot_writers", Comm::world().distributed() && h5::ranks_write_together()
                                ? std::string("every rank (parallel HDF5)")
                                : std::string("rank 0"));
  j.add("time", s.time());
  j.add("steps", steps);
  j.add("total_steps", s.steps());
  j.add("wall_seconds", wall);
  j.add("particle_steps_per_second", wall > 0 ? static_cast<double>(n) * steps / wall : 0.0);
  const double compute = wall - s.times().seconds(Phase::Output);
  j.add("particle_steps_per_second_without_output",
        compute > 0 ? static_cast<double>(n) * steps / compute : 0.0);
  JsonObject phases;
  for (int p = 0; p < static_cast<int>(Phase::Count); ++p)
    phases.add(std::string(kPhaseNames[p]) + "_seconds", s.times().seconds(static_cast<Phase>(p)));
  phases.add("density_iterations_per_step", s.mean_density_iterations());
  phases.add("density_visits_per_particle_step", s.mean_density_visits());
  j.add_object("phases", phases);
  // Particle updates: particles given density, forces and a kick, summed over
  // (sub)steps; all-active: what the same substeps would cost with every
  // particle active (a global run takes about as many steps as the substeps).
  JsonObject ts;
  const StepCounts c = s.step_counts();
  ts.add("mode", std::string(s.individual_steps() ? "individual" : "global"));
  const long updates = s.individual_steps() ? c.updates : n * steps;
  ts.add("particle_updates", updates);
  ts.add("all_active_updates", n * steps);
  ts.add("update_speedup", updates > 0 ? static_cast<double>(n * steps) / updates : 1.0);
  if (s.individual_steps()) {
    ts.add("limiter", scene.physics.step_limiter);
    if (scene.physics.step_limiter) ts.add("limiter_ratio", scene.physics.step_ratio);
    ts.add("woken_updates", c.woken);
    ts.add("blocks", c.blocks);
    std::vector<long> per_bin;
    int deepest = 0;
    for (int b = 0; b <= kMaxBin; ++b)
      if (c.per_bin[b]) deepest = b;
    for (int b = 0; b <= deepest; ++b) per_bin.push_back(c.per_bin[b]);
    ts.add("particle_steps_per_bin", per_bin);
  }
  j.add_object("time_steps", ts);
  if (healthy && !Comm::world().distributed()) {  // (a pass over one rank's whole cell list)
    const auto [dens_stats, force_stats] = s.candidate_stats();
    JsonObject cand;
    cand.add("density", dens_stats.per_neighbour());
    cand.add("force", force_stats.per_neighbour());
    cand.add("neighbours_per_particle", dens_stats.neighbours_per_particle);
    j.add_object("candidates_per_neighbour", cand);
  }
  j.add("peak_rss_bytes", peak_rss_bytes());
  j.add("peak_rss_bytes_per_particle",
        static_cast<double>(peak_rss_bytes()) / std::max<std::size_t>(1, s.particles().size()));
  j.add("backend", Kokkos::DefaultExecutionSpace::name());
  j.add("threads", Kokkos::DefaultExecutionSpace().concurrency());
  j.add("kokkos_version", static_cast<long>(KOKKOS_VERSION));
  j.add("precision", std::string(sizeof(Real) == sizeof(double) ? "double" : "float"));
  j.add("active_terms", active_terms(scene.physics));
  j.add("bytes_per_particle", static_cast<long>(s.particles().bytes_per_particle()));
  j.add("scratch_bytes_per_particle", static_cast<long>(s.scratch_bytes_per_particle()));
  j.add("last_good_checkpoints", last_good.checkpoints());
  j.add("last_good_checkpoint_seconds", last_good.checkpoint_seconds());
  j.add("restarted_from", req.restart);
  return j;
}

template <int Dim, class K>
int run_simulation(SceneDoc& doc, const Scene& scene, const SceneKind& kind, StartState<Dim>& start,
                   const RunRequest& req, const std::string& out) {
  namespace fs = std::filesystem;
  std::unique_ptr<Simulation<Dim, K>> sim;
  int next_snapshot = 0;
  std::vector<XdmfEntry> entries;
  const Box<Dim> box = start.box();
  if (req.restart.empty() && start.loaded) {
    sim = std::make_unique<Simulation<Dim, K>>(std::move(start.particles), box, scene.physics,
                                               typename Simulation<Dim, K>::FromParticles{});
  } else if (req.restart.empty()) {
    sim = std::make_unique<Simulation<Dim, K>>(start.ic, scene.physics);
    start.ic = InitialConditions<Dim>{box};  // the particles live on the device now: free the host copy
  } else {
    const int k = snapshot_index(req.restart);
    ParticleSet<Dim> ps(snapshot_time_and_count(req.restart).second, scene.physics.required_fields());
    SnapshotInfo info;
    read_snapshot(req.restart, ps, info);
    sim = std::make_unique<Simulation<Dim, K>>(std::move(ps), box, scene.physics, info.time, info.step,
                                               info.last_dt);
    next_snapshot = k + 1;
    for (int j = 0; j <= k; ++j) {  // the series so far, as the folder holds it
      const std::string f = (fs::path(req.restart).parent_path() / snapshot_name(j)).string();
      if (!fs::exists(f)) continue;
      const auto [time, count] = snapshot_time_and_count(f);
      entries.push_back({snapshot_name(j), time, count});
    }
  }
  auto& s = *sim;
  // Several ranks: every rank steps its own particles. Snapshots: with parallel
  // HDF5 every rank writes its own rows of the one file (collective writes);
  // without it rank 0 writes every rank's particles, gathered. Every other file
  // is rank 0's.
  const Comm& comm = Comm::world();
  const bool root = comm.root();
  const bool together = comm.distributed() && h5::ranks_write_together();
  const Comm* writers = together ? &comm : nullptr;
  auto on_root_with_all = [&](const ParticleSet<Dim>& local, const auto& f) {
    if (!comm.distributed()) return f(local);
    const ParticleSet<Dim> all = gather_on_root(comm, local);
    if (root) f(all);
  };
  auto for_snapshot = [&](const ParticleSet<Dim>& local, const auto& f) {
    if (together) return f(local);
    on_root_with_all(local, f);
  };
  const long n_all = s.global_size();
  const auto fields = snapshot_fields(s.particles());
  const std::string out_s = out;
  std::string overrides;
  for (const auto& a : doc.assignments()) overrides += a + "\n";
  // The next snapshot of the series (the run's state, or the last good one) and
  // the XDMF file listing it; returns its path.
  auto write_output = [&](const ParticleSet<Dim>& particles, double time, long steps, double last_dt) {
    auto scope = s.times().time(Phase::Output);
    const std::string name = snapshot_name(next_snapshot++);
    const std::string path = (fs::path(out_s) / name).string();
    write_snapshot(path, particles, s.box(), scene.physics,
                   SnapshotInfo{time, steps, last_dt, doc.text(), scene.name, overrides, start.units},
                   "snapshot", writers);
    entries.push_back({name, time, static_cast<std::size_t>(n_all)});
    if (root) write_xdmf((fs::path(out_s) / "snapshots.xmf").string(), entries, fields);
    return path;
  };
  LastGoodState last_good(out, scene.last_good_every, scene.last_good_seconds, root);
  auto write_state = [&] {
    for_snapshot(s.particles(), [&](const ParticleSet<Dim>& all) {
      last_good.snapshot_coming();
      last_good.snapshot_written(write_output(all, s.time(), s.steps(), s.last_dt()), s.time(), s.steps());
    });
  };
  std::optional<DiagnosticsCsv> diag;
  if (root) diag.emplace((fs::path(out) / "diagnostics.csv").string(), !req.restart.empty());
  const Diagnostics d0 = s.diagnostics();
  if (req.restart.empty()) {
    if (root) diag->write(0, d0);
    write_state();
  } else {
    last_good.snapshot_written(req.restart, s.time(), s.steps());
  }
  if (root)
    std::fprintf(stderr,
                 "ksph: %s (%s, %dD): %ld particles%s, %zu bytes/particle, t %.4g -> %.4g, output in %s\n",
                 scene.name.c_str(), scene.kind.c_str(), Dim, n_all,
                 comm.distributed() ? (" on " + std::to_string(comm.size()) + " ranks").c_str() : "",
                 s.particles().bytes_per_particle(), s.time(), scene.t_end, out.c_str());
  Progress progress(scene.t_end, static_cast<std::size_t>(n_all), root ? scene.progress_seconds : 1e300);
  if (root) progress.start(s.steps(), s.time());
  s.times().reset();  // the phases of the step loop, not of the set-up
  const auto t0 = std::chrono::steady_clock::now();
  const long first_step = s.steps();
  int max_unconverged = 0;
  const long nan_step = injected_nan_step();
  auto seconds_so_far = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // several ranks: each (sub)step's own work on this rank, its wall time less
  // the time inside MPI calls (what the slowest rank's work makes the others wait)
  std::vector<double> step_work;
  const double mpi_at_start = comm.seconds_in_mpi();  // the set-up's calls are not the loop's
  double work_mark = 0.0, mpi_mark = mpi_at_start;
  try {
    for (double t_out : scene.output_times) {
      if (t_out <= s.time() * (1 + 1e-14)) continue;
      s.advance_to(t_out, [&](const Simulation<Dim, K>& sm) {
        if (comm.distributed()) {
          const double w = seconds_so_far(), m = comm.seconds_in_mpi();
          step_work.push_back((w - work_mark) - (m - mpi_mark));
          work_mark = w, mpi_mark = m;
        }
        if (sm.steps() == nan_step) inject_nan(sm.particles());
        StateFault fault = check_state(sm.particles());
        bool bad = fault.found;
        if (comm.distributed() &&
            (bad = comm.any(fault.found)))  // every rank stops; rank 0 names the particle
          on_root_with_all(sm.particles(), [&](const ParticleSet<Dim>& all) { fault = check_state(all); });
        if (bad)
          throw StateFailure(
              "step " + std::to_string(sm.steps()) + ", t = " + format_g(sm.time()) + ": " + fault.describe(),
              fault);
        // only a synchronised state can be restarted (individual steps: every block's end);
        // rank 0's clock decides for every rank
        bool keep = sm.synchronised() && root && last_good.due(sm.steps());
        if (comm.distributed()) keep = comm.max(keep ? 1.0 : 0.0) > 0.0;
        if (keep) {
          auto scope = s.times().time(Phase::Output);
          for_snapshot(sm.particles(), [&](const ParticleSet<Dim>& all) {
            last_good.keep(sm.time(), sm.steps(), [&](const std::string& path) {
              write_snapshot(
                  path, all, sm.box(), scene.physics,
                  SnapshotInfo{sm.time(), sm.steps(), sm.last_dt(), doc.text(), scene.name, overrides},
                  "last_good", writers);
            });
          });
        }
        max_unconverged = std::max(max_unconverged, sm.last_density_report().unconverged);
        // individual steps: a row at every synchronised time (between them some
        // particles are only predicted), global steps: every diagnostics_every steps
        if (sm.individual_steps() ? sm.synchronised() : sm.steps() % scene.diagnostics_every == 0) {
          auto scope = s.times().time(Phase::Output);
          const Diagnostics d = sm.diagnostics();
          if (root) diag->write(sm.steps(), d);
        }
        if (root) progress.update(sm.steps(), sm.time(), sm.last_dt());
      });
      write_state();
    }
  } catch (const OutputError&) {
    throw;  // the disk failed: nothing more can be written
  } catch (const std::runtime_error& e) {
    progress.finish();
    // A failure inside a step (neighbour search, time step) names no particle: look for one.
    const auto* sf = dynamic_cast<const StateFailure*>(&e);
    if (comm.distributed() && !sf) {  // one rank's own failure: no rank may wait for it in a collective
      std::fprintf(stderr, "ksph: error: rank %d of %d: step %ld, t = %s: %s\n", comm.rank(), comm.size(),
                   s.steps() + 1, format_g(s.time()).c_str(), e.what());
      comm.abort(1);
    }
    s.gather_step_counts();
    if (!root) throw RunFailure("the run failed (rank 0 reports it)");
    const StateFault fault = sf ? sf->fault : check_state(s.particles());
    std::string what = sf ? e.what()
                          : "step " + std::to_string(s.steps() + 1) + ", t = " + format_g(s.time()) + ": " +
                                e.what() + (fault.found ? "; first bad " + fault.describe() : "");
    std::string kept;
    if (!last_good.empty()) {
      bool renamed = false;
      const std::string name = snapshot_name(next_snapshot);
      kept = last_good.hand_over((fs::path(out_s) / name).string(), renamed);
      if (renamed) {  // the checkpoint joins the series
        ++next_snapshot;
        entries.push_back({name, last_good.time(), static_cast<std::size_t>(n_all)});
        write_xdmf((fs::path(out_s) / "snapshots.xmf").string(), entries, fields);
      }
      what += "; the last good state (step " + std::to_string(last_good.steps()) +
              ", t = " + format_g(last_good.time()) + ") is " + kept + " (ksph run --restart " + kept + ")";
    }
    JsonObject failure;
    failure.add("message", std::string(e.what()));
    failure.add("step", sf ? s.steps() : s.steps() + 1);
    failure.add("time", s.time());
    if (fault.found) {
      failure.add("particle_id", static_cast<long>(fault.id));
      failure.add("field", fault.field);
      failure.add("value", fault.value);
      failure.add("expected", fault.expected);
    }
    failure.add("last_good_snapshot", kept);
    failure.add("last_good_time", last_good.empty() ? 0.0 : last_good.time());
    JsonObject j =
        run_summary(scene, req, s, last_good, seconds_so_far(), s.steps() - first_step, false, n_all);
    j.add("status", std::string("failed"));
    j.add_object("failure", failure);
    write_file_atomically((fs::path(out) / "summary.json").string(), j.str() + "\n", "summary");
    throw RunFailure("the run failed at " + what + "; summary.json marks it failed");
  }
  if (root) progress.finish();
  if (root) last_good.discard();
  const double wall = seconds_so_far(), mpi_in_loop = comm.seconds_in_mpi() - mpi_at_start;
  const Diagnostics d1 = s.diagnostics();
  std::optional<ParticleSet<Dim>> gathered;  // several ranks: every particle, on rank 0
  if (comm.distributed()) gathered = gather_on_root(comm, s.particles());
  s.gather_step_counts();
  // several ranks: each rank's particles, step time outside the exchange, exchange time,
  // bytes sent and received, messages sent, ghosts per owned particle (mean over the
  // gatherings), the time inside MPI calls (moving data and waiting for the other ranks),
  // the per-step imbalance, then each phase's seconds and, of them, the time inside MPI calls
  constexpr int kPhases = static_cast<int>(Phase::Count);
  constexpr int kPerRank = 9 + 2 * kPhases;
  std::vector<double> per_rank;
  if (const auto* dist = s.distribution()) {
    // the sum over steps of (the slowest rank's work at the step - this rank's):
    // the least it waited for the others, however its messages were timed
    std::vector<double> slowest(step_work);
    comm.max(slowest);
    double waited = 0.0;
    for (std::size_t t = 0; t < step_work.size(); ++t) waited += slowest[t] - step_work[t];
    const double exchange = s.times().seconds(Phase::Exchange);
    const double owned = static_cast<double>(s.particles().size());
    const double ghosts =
        dist->ghost_sets() ? static_cast<double>(dist->ghost_rows()) / dist->ghost_sets() : 0.0;
    double mine[kPerRank] = {owned,
                             wall - exchange - s.times().seconds(Phase::Output),
                             exchange,
                             static_cast<double>(dist->bytes_sent()),
                             static_cast<double>(dist->bytes_received()),
                             static_cast<double>(dist->messages_sent()),
                             owned > 0 ? ghosts / owned : 0.0,
                             mpi_in_loop,
                             waited};
    for (int p = 0; p < kPhases; ++p) {
      mine[9 + p] = s.times().seconds(static_cast<Phase>(p));
      mine[9 + kPhases + p] = s.times().mpi_seconds(static_cast<Phase>(p));
    }
    std::vector<long> counts;
    comm.gather(mine, kPerRank, per_rank, counts);
  }
  if (!root) return 0;
  const ParticleSet<Dim>& all = gathered ? *gathered : s.particles();

  // analysis against the exact or analytic solution
  HostState<Dim> st;
  st.box = s.box();
  st.time = s.time();
  for (int d = 0; d < Dim; ++d) {
    st.x[d] = host_component(all, Vector::Position, d);
    st.v[d] = host_component(all, Vector::Velocity, d);
  }
  st.m = host_scalar(all, Scalar::Mass);
  st.rho = host_scalar(all, Scalar::Density);
  st.P = host_scalar(all, Scalar::Pressure);
  st.h = host_scalar(all, Scalar::SmoothingLength);
  JsonObject errors;
  if (auto ana = kind.analysis<Dim>()) {  // each kind owns its analysis and its extra files
    const AnalysisResult r = ana(doc, scene, st);
    for (const auto& [k, v] : r.errors) errors.add(k, v);
    for (const auto& [name, text] : r.files)
      write_file_atomically((fs::path(out) / name).string(), text, "profile");
  }
  const long steps = s.steps() - first_step;
  JsonObject j = run_summary(scene, req, s, last_good, wall, steps, true, n_all);
  j.add("status", std::string("completed"));
  JsonObject cons;
  cons.add("mass_initial", d0.mass);
  cons.add("mass_final", d1.mass);
  cons.add("energy_initial", d0.total());
  cons.add("energy_final", d1.total());
  cons.add("energy_relative_drift",
           d0.total() != 0 ? (d1.total() - d0.total()) / std::fabs(d0.total()) : 0.0);
  for (int d = 0; d < 3; ++d)
    cons.add(std::string("momentum_drift_") + "xyz"[d], d1.momentum[d] - d0.momentum[d]);
  cons.add("max_unconverged_h", max_unconverged);
  j.add_object("conservation", cons);
  j.add_object("errors", errors);
  if (const auto* dist = s.distribution()) {  // how the ranks shared the run
    JsonObject r;
    std::vector<double> column[kPerRank];
    for (std::size_t k = 0; k + kPerRank <= per_rank.size(); k += kPerRank)
      for (int c = 0; c < kPerRank; ++c) column[c].push_back(per_rank[k + c]);
    r.add("particles", column[0]);
    r.add("step_seconds_outside_exchange", column[1]);
    r.add("exchange_seconds", column[2]);
    r.add("bytes_sent", column[3]);
    r.add("bytes_received", column[4]);
    r.add("messages_sent", column[5]);
    r.add("ghosts_per_owned", column[6]);
    r.add("mpi_seconds", column[7]);
    r.add("step_imbalance_seconds", column[8]);
    JsonObject phases, phases_mpi;  // each rank's phase times, and their time inside MPI calls
    for (int p = 0; p < kPhases; ++p) {
      phases.add(std::string(kPhaseNames[p]) + "_seconds", column[9 + p]);
      phases_mpi.add(std::string(kPhaseNames[p]) + "_seconds", column[9 + kPhases + p]);
    }
    r.add_object("phases", phases);
    r.add_object("phases_in_mpi", phases_mpi);
    // evaluations repeated because h outgrew a domain cell's halo (every rank repeats them together)
    r.add("halo_retries", s.halo_retries());
    r.add("work_imbalance", dist->imbalance());
    r.add("recuts", dist->recuts());
    j.add_object("per_rank", r);
  }
  write_file_atomically((fs::path(out) / "summary.json").string(), j.str() + "\n", "summary");
  std::fprintf(stderr,
               "ksph: done: %ld steps in %.2f s (%.3g particle-steps/s); wrote %d snapshots, snapshots.xmf, "
               "diagnostics.csv, summary.json in %s\n",
               steps, wall, wall > 0 ? static_cast<double>(n_all) * steps / wall : 0.0, next_snapshot,
               out.c_str());
  std::string line;
  for (int p = 0; p < static_cast<int>(Phase::Count); ++p) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s %.1f%%", p ? ", " : "", kPhaseNames[p],
                  wall > 0 ? 100.0 * s.times().seconds(static_cast<Phase>(p)) / wall : 0.0);
    line += buf;
  }
  std::fprintf(stderr, "ksph: time per phase: %s; %.2f density iterations per step\n", line.c_str(),
               s.mean_density_iterations());
  return 0;
}

template <int Dim>
int run_dimension(SceneDoc& doc, Scene& scene, const SceneKind& kind, const RunRequest& req) {
  namespace fs = std::filesystem;
  StartState<Dim> start;
  if (const auto load = kind.loader<Dim>()) {
    auto lp = load(doc, scene, req.restart);  // a restart: the box only, from the snapshot's header
    start.ic.box = lp.box;
    start.units = std::move(lp.units);
    start.loaded = lp.loaded;
    start.particles = std::move(lp.particles);
  } else {
    start.ic = kind.generator<Dim>()(doc, scene);
  }
  doc.check_all_used();
  try {
    scene.physics.validate();
    start.ic.box.validate();
  } catch (const std::invalid_argument& e) {
    throw SceneError(doc.file() + ": " + e.what());
  }
  if (req.restart.empty() && start.size() == 0)
    throw SceneError(doc.file() + ": the scene generates no particles");
  const Comm& comm = Comm::world();
  if (!req.write_initial.empty()) {  // the initial conditions as a particle file, and nothing else
    if (!comm.root()) return 0;
    write_initial_file<Dim>(
        req.write_initial,
        start.loaded ? initial_columns(start.particles) : initial_columns(start.ic, scene.physics),
        start.box(), start.units);
    std::fprintf(stderr, "ksph: wrote the initial conditions of %s (%zu particles) to %s\n",
                 scene.name.c_str(), start.size(), req.write_initial.c_str());
    return 0;
  }
  std::string out = req.out_dir.empty() ? scene.out_dir : req.out_dir;
  if (!req.restart.empty() && req.out_dir.empty()) out = fs::path(req.restart).parent_path().string();
  if (out.empty()) out = ".";
  const std::size_t bytes = ParticleSet<Dim>(0, scene.physics.required_fields())
                                .bytes_per_particle();  // what the run will allocate
  if (req.check_only) {
    if (!comm.root()) return 0;
    // the keys of the kind's own method that apply here (no conductivity keys without it)
    const KindMethod km = kind_method(scene.method_kind, scene.physics.gamma, Dim);
    std::string keys;
    for (const auto& k : km.keys)
      if (scene.physics.formulation == Formulation::Energy || k.rfind("physics.conductivity.", 0) != 0)
        keys += (keys.empty() ? "" : ", ") + k;
    const std::string why = keys.empty() ? "" : keys + " (" + km.why + ")";
    std::string terms;
    for (const auto& t : active_terms(scene.physics)) terms += (terms.empty() ? "" : ", ") + t;
    std::printf(
        "%s: ok: %s, kind %s, %dD, %zu particles, %zu bytes/particle, t_end "
        "%g, %zu snapshots -> %s\n  time steps: %s\n  terms: %s\n%s",
        doc.file().c_str(), scene.name.c_str(), scene.kind.c_str(), Dim, start.size(), bytes, scene.t_end,
        scene.output_times.size() + 1, out.c_str(),
        scene.physics.individual_steps_active()
            ? (scene.physics.step_limiter
                   ? "individual (power-of-two bins, limiter on, neighbours' steps within " +
                         std::to_string(scene.physics.step_ratio) + "x)"
                   : std::string("individual (power-of-two bins, limiter OFF)"))
                  .c_str()
            : "global",
        terms.c_str(), why.empty() ? "" : ("  method: " + why + "\n").c_str());
    return 0;
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || access(out.c_str(), W_OK) != 0)
    throw SceneError(doc.file() + ": output folder '" + out + "' is not writable" +
                     (ec ? " (" + ec.message() + ")" : ""));
  return with_kernel<Dim>(scene.physics.kernel, [&](auto tag) {
    using K = typename decltype(tag)::type;
    return run_simulation<Dim, K>(doc, scene, kind, start, req, out);
  });
}

}  // namespace ksph
