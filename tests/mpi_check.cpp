// One distributed run for tests/test_mpi.py: `mpirun -np R mpi_check CASE OUT`
// steps CASE on R ranks and writes, from rank 0, every particle's state in id
// order (binary doubles: id, x, v, thermal variable, rho, h, alpha, neighbour
// count) plus the run's totals, so the driver can compare R = 1, 2, 3 bit for
// bit. CASE "neighbours" instead checks the first density pass's neighbour
// counts against a brute-force count over every pair and fails on a mismatch.
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "core/kokkos_args.hpp"
#include "parallel/distribution.hpp"
#include "parallel/gather.hpp"
#include "scene/shock_tube.hpp"
#include "scene/uniform_box.hpp"
#include "sim/host_copy.hpp"
#include "sim/simulation.hpp"

using namespace ksph;

namespace {

template <class View>
auto test_host(const View& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

template <int Dim>
void jitter_velocities(InitialConditions<Dim>& ic, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, sigma);
  for (auto& v : ic.v)
    for (auto& c : v) c = N(rng);
}

// Rank 0 writes the gathered state in id order; returns the particle count.
template <class Sim>
long write_state(const Sim& sim, const std::string& out, int steps) {
  const Comm& comm = Comm::world();
  const auto all = gather_on_root(comm, sim.particles());
  const auto d = sim.diagnostics();
  if (!comm.root()) return 0;
  constexpr int Dim = Sim::Particles::dim;
  const auto ids = host_ids(all);
  std::vector<std::vector<double>> cols;
  for (int k = 0; k < Dim; ++k) cols.push_back(host_component(all, Vector::Position, k));
  for (int k = 0; k < Dim; ++k) cols.push_back(host_component(all, Vector::Velocity, k));
  for (Scalar f : {Scalar::InternalEnergy, Scalar::Entropy, Scalar::Density, Scalar::SmoothingLength,
                   Scalar::ViscosityAlpha, Scalar::DiffusionAlpha, Scalar::NeighborCount})
    if (all.has(f)) cols.push_back(host_scalar(all, f));
  std::map<ParticleId, std::size_t> order;
  for (std::size_t i = 0; i < ids.size(); ++i) order[ids[i]] = i;
  if (order.size() != ids.size()) {
    std::fprintf(stderr, "mpi_check: %zu particles but %zu distinct ids\n", ids.size(), order.size());
    std::exit(1);
  }
  std::ofstream f(out, std::ios::binary);
  const double head[] = {static_cast<double>(ids.size()),
                         static_cast<double>(cols.size() + 1),
                         d.mass,
                         d.total(),
                         d.momentum[0],
                         d.momentum[1],
                         d.momentum[2],
                         static_cast<double>(steps)};
  f.write(reinterpret_cast<const char*>(head), sizeof head);
  for (const auto& [id, i] : order) {
    const double idd = static_cast<double>(id);
    f.write(reinterpret_cast<const char*>(&idd), 8);
    for (const auto& c : cols) f.write(reinterpret_cast<const char*>(&c[i]), 8);
  }
  std::printf("ranks=%d particles=%zu steps=%d t=%.6g mass=%.17g energy=%.17g\n", comm.size(), ids.size(),
              steps, sim.time(), d.mass, d.total());
  return static_cast<long>(ids.size());
}

// What a case asks of the domain cuts besides the bitwise particles.
enum class Cuts { Any, Recut, Balanced };

// steps global steps, or (individual steps) to time t_end in `pieces` equal
// intervals (each ends a block; the domains may be cut again between blocks).
template <int Dim, class K>
int run(const InitialConditions<Dim>& ic, const PhysicsOptions& o, int steps, const std::string& out,
        Cuts cuts = Cuts::Any, double t_end = 0.0, int pieces = 1) {
  Simulation<Dim, K> sim(ic, o);
  if (const char* e = std::getenv("MPI_CHECK_STEPS")) steps = std::atoi(e);  // to find where runs part
  if (o.individual_steps_active()) {
    for (int k = 1; k <= pieces; ++k) sim.advance_to(t_end * k / pieces);
    steps = static_cast<int>(sim.steps());
    sim.gather_step_counts();
    const StepCounts c = sim.step_counts();
    if (Comm::world().root())
      std::printf("individual steps: %ld substeps, %ld updates (%ld woken), %ld blocks\n", c.substeps,
                  c.updates, c.woken, c.blocks);
  } else {
    for (int s = 0; s < steps; ++s) sim.step(sim.stable_dt());
  }
  write_state(sim, out, steps);
  if (const auto* d = sim.distribution()) {
    std::printf(
        "rank %d: %d owned, %ld migrated, %ld ghost rows (%ld halo boxes left out by active regions), "
        "%ld halo retries, %ld re-cuts, work imbalance %.3f\n",
        Comm::world().rank(), d->owned_count(), d->migrated(), d->ghost_rows(), d->halo_boxes_left_out(),
        sim.halo_retries(), d->recuts(), d->imbalance());
    // under individual steps a substep gathers the ghosts around the cells where particles may be
    // active, not the whole halo (the 1-rank comparison checks that nothing it needed was left out)
    if (o.individual_steps_active() && Comm::world().sum(d->halo_boxes_left_out()) == 0) {
      std::fprintf(stderr, "mpi_check: no substep's active region narrowed the halo\n");
      return 1;
    }
    if (cuts != Cuts::Any && d->recuts() == 0) {
      std::fprintf(stderr, "mpi_check: the work moved but the domains were never cut again\n");
      return 1;
    }
    // the cut follows the work (the blast's hot, often updated particles), not the particle count
    if (cuts == Cuts::Balanced && d->imbalance() > kRecutImbalance) {
      std::fprintf(stderr, "mpi_check: the most loaded rank holds %.3f x the mean work\n", d->imbalance());
      return 1;
    }
  }
  return 0;
}

// Neighbour counts of the first density pass against brute force over every
// pair and every image: the nearest periodic image, and on a wall axis the
// mirror images across both walls (a particle's own mirror counts).
template <int Dim, class K>
int neighbours(const InitialConditions<Dim>& ic, const std::string& out, bool thin_slab = false) {
  PhysicsOptions o;
  Simulation<Dim, K> sim(ic, o);
  const Comm& comm = Comm::world();
  const Box<Dim> box = ic.box;
  if (thin_slab) {  // 1D: the middle rank's particles span less than their neighbours' supports
    const auto x = host_component(sim.particles(), Vector::Position, 0);
    const auto h = host_scalar(sim.particles(), Scalar::SmoothingLength);
    double lo = 1e300, hi = -1e300, hmax = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      lo = std::min(lo, x[i]), hi = std::max(hi, x[i]), hmax = std::max(hmax, h[i]);
    const double reach = K::radius * comm.max(hmax);
    std::printf("rank %d: %zu particles in [%.4f, %.4f] (width %.4f), largest support %.4f\n", comm.rank(),
                x.size(), lo, hi, hi - lo, reach);
    const bool thin = !x.empty() && hi - lo < reach;
    if (comm.size() == 3 && !comm.any(comm.rank() == 1 && thin)) {
      if (comm.root()) std::fprintf(stderr, "mpi_check: the middle rank does not hold a thin slab\n");
      return 1;
    }
  }
  const auto all = gather_on_root(comm, sim.particles());
  if (!comm.root()) return 0;
  std::vector<std::vector<double>> x(Dim);
  for (int d = 0; d < Dim; ++d) x[d] = host_component(all, Vector::Position, d);
  const auto h = host_scalar(all, Scalar::SmoothingLength), nnb = host_scalar(all, Scalar::NeighborCount);
  const std::size_t n = h.size();
  int images = 1;  // per wall axis: j itself and its mirrors across the lower and the upper wall
  for (int d = 0; d < Dim; ++d) images *= box.wall[d] ? 3 : 1;
  long bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double R = K::radius * h[i];
    long c = 0;
    for (std::size_t j = 0; j < n; ++j)
      for (int img = 0; img < images; ++img) {
        double r2 = 0.0;
        bool mirrored = false;
        for (int d = 0, code = img; d < Dim; ++d) {
          double xj = x[d][j];
          if (box.wall[d]) {
            const int k = code % 3;
            code /= 3;
            if (k == 1) xj = 2 * box.lo[d] - xj;
            if (k == 2) xj = 2 * (box.lo[d] + box.extent[d]) - xj;
            mirrored = mirrored || k != 0;
          }
          double dx = x[d][i] - xj;
          if (box.periodic[d]) dx -= box.extent[d] * std::floor(dx / box.extent[d] + 0.5);
          r2 += dx * dx;
        }
        c += (j != i || mirrored) && r2 < R * R;  // the count leaves out i itself
      }
    if (c != std::lround(nnb[i])) {
      if (bad < 5)
        std::fprintf(stderr, "particle %zu: %ld neighbours by brute force, %g found\n", i, c, nnb[i]);
      ++bad;
    }
  }
  std::printf("ranks=%d particles=%zu neighbour counts checked, %ld wrong\n", comm.size(), n, bad);
  std::ofstream(out) << bad << "\n";
  return bad == 0 && n == ic.size() ? 0 : 1;
}

// The pairs each rank's force pass sweeps: owned-owned, owned-ghost and
// ghost-ghost pairs within the larger support (a 3D periodic jittered box, the
// ICs' h, the halo of a force evaluation). Every pair of the box must be found
// once as owned-owned or on both ranks as owned-ghost: the halo holds every
// partner. The census says what the half shell over owned and ghost
// particles costs against a reverse halo (owned-ghost pairs once, no
// ghost-ghost pair, one more message of reactions per force pass).
int pair_census(const std::string& out) {
  using K = CubicSpline<3>;
  const char* e = std::getenv("MPI_CHECK_N");
  const int side = e ? std::atoi(e) : 24;  // 24^3: a halo that holds part of the other ranks (16^3: all)
  Box<3> b;
  b.lo = {0, 0, 0}, b.extent = {1, 1, 1}, b.periodic = {true, true, true};
  const auto ic = make_uniform_box<3>(b, side, 1.0, 1.0, Placement::Jittered, 0.3, 7, 1.2348);
  PhysicsOptions o;
  o.eta = 1.2348;  // the particles' (the grid follows it)
  const Comm& comm = Comm::world();
  auto wrap = [](double d) { return d - std::floor(d + 0.5); };
  auto count = [&](const std::vector<std::vector<double>>& x, const std::vector<double>& h, std::size_t own,
                   long(&c)[3]) {
    const std::size_t n = h.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        double r2 = 0.0;
        for (int d = 0; d < 3; ++d) r2 += wrap(x[d][i] - x[d][j]) * wrap(x[d][i] - x[d][j]);
        const double R = K::radius * std::max(h[i], h[j]);
        if (r2 < R * R) ++c[(i >= own) + (j >= own)];
      }
  };
  auto host = [](const ParticleSet<3>& ps, std::vector<std::vector<double>>& x, std::vector<double>& h) {
    x.clear();
    for (int d = 0; d < 3; ++d) x.push_back(host_component(ps, Vector::Position, d));
    h = host_scalar(ps, Scalar::SmoothingLength);
  };
  ParticleSet<3> ps = upload<3, Kokkos::DefaultExecutionSpace>(ic, o);
  std::vector<std::vector<double>> x;
  std::vector<double> h;
  long all[3] = {0, 0, 0};
  if (comm.root()) {
    host(ps, x, h);
    count(x, h, h.size(), all);
  }
  long mine[3] = {0, 0, 0};
  double hmax = 0.0;
  for (double v : host_scalar(ps, Scalar::SmoothingLength)) hmax = std::max(hmax, v);
  Distribution<3, Kokkos::DefaultExecutionSpace> dist(comm, b);
  dist.keep_owned(ps);
  // as a force evaluation: the support and a cell
  const double cell = force_cell_grid<3, K, Kokkos::DefaultExecutionSpace>(b, hmax, ic.size(), o).width;
  const double width = 1.1 * K::radius * hmax + cell;
  dist.add_ghosts(ps, std::vector<double>(dist.map().cells(), width));  // one width: the model's uniform box
  host(ps, x, h);
  count(x, h, static_cast<std::size_t>(dist.owned_count()), mine);
  const long oo = comm.sum(mine[0]), og = comm.sum(mine[1]), gg = comm.sum(mine[2]);
  const long ghosts = comm.sum(static_cast<long>(ps.size()) - dist.owned_count());
  std::printf("rank %d: %d owned, %ld ghosts; pairs owned-owned %ld, owned-ghost %ld, ghost-ghost %ld\n",
              comm.rank(), dist.owned_count(), static_cast<long>(ps.size()) - dist.owned_count(), mine[0],
              mine[1], mine[2]);
  if (!comm.root()) return 0;
  const long swept = oo + og + gg, reverse = oo + og / 2;
  std::printf(
      "ranks=%d particles=%zu halo width %.4f: %ld ghosts (%.2f per particle); pairs in the box %ld; "
      "swept over all ranks %ld (%.2fx), with a reverse halo %ld (%.2fx)\n",
      comm.size(), ic.size(), width, ghosts, static_cast<double>(ghosts) / ic.size(), all[0], swept,
      static_cast<double>(swept) / all[0], reverse, static_cast<double>(reverse) / all[0]);
  std::ofstream(out) << swept << " " << reverse << "\n";
  if (og % 2 != 0 || reverse != all[0]) {
    std::fprintf(stderr, "mpi_check: %ld owned-owned + %ld / 2 owned-ghost pairs, but the box has %ld\n", oo,
                 og, all[0]);
    return 1;
  }
  return 0;
}

// Ghosts that sort before a rank's own particles arrive in front of them
// (add_ghosts given the bin's grid), so the bin moves only the owned particles
// among ghosts. Placed after them all, on a rank whose ghosts sort first it
// moved every owned particle. Counted at the second bin with ghosts (the
// steady state of a run: the first bin sorted the owned particles among the
// ghosts). Fails when, over all ranks, the front placement moves more than
// two thirds of what the placement after them moves; on 2 ranks (the cut is a
// plane across z, the bin's slowest axis) also when it moves more than a third
// of a rank's particles; and when no rank's ghosts sort first (a test of nothing).
int front_ghosts(const std::string& out) {
  using K = CubicSpline<3>;
  using Space = Kokkos::DefaultExecutionSpace;
  Box<3> b;
  b.lo = {0, 0, 0}, b.extent = {1, 1, 1}, b.periodic = {true, true, true};
  const auto ic = make_uniform_box<3>(b, 20, 1.0, 1.0, Placement::Jittered, 0.3, 7, 1.2348);
  PhysicsOptions o;
  o.eta = 1.2348;
  const Comm& comm = Comm::world();
  // owned particles the second bin with ghosts moves (one bin without ghosts put them in cell order)
  auto owned_moved = [&](bool in_front, int& owned) {
    ParticleSet<3, Space> ps = upload<3, Space>(ic, o);
    Distribution<3, Space> dist(comm, b);
    dist.keep_owned(ps);
    double hmax = 0.0;
    for (double v : host_scalar(ps, Scalar::SmoothingLength)) hmax = std::max(hmax, v);
    hmax = comm.max(hmax);
    const CellGrid<3> grid = force_cell_grid<3, K, Space>(b, hmax, ic.size(), o);
    CellList<3, Space> cells;
    cells.build(grid, ps.position(), ps.size(), ps.ids());
    ps.reorder(cells.permutation());
    const double width = 1.1 * K::radius * hmax + grid.width;
    long moved = 0;
    for (int round = 0; round < 2; ++round) {
      if (round) dist.drop_ghosts(ps);
      dist.add_ghosts(ps, std::vector<double>(dist.map().cells(), width), nullptr, nullptr, nullptr,
                      in_front ? &grid : nullptr);
      cells.build(grid, ps.position(), ps.size(), ps.ids());
      dist.locate(cells.permutation());
      const auto perm = test_host(cells.permutation());
      const auto flag = test_host(dist.owned_flags());
      moved = 0;
      for (std::size_t s = 0; s < ps.size(); ++s) moved += flag(s) && perm(s) != static_cast<int>(s);
      ps.reorder(cells.permutation());
    }
    owned = dist.owned_count();
    return moved;
  };
  int owned = 0;
  const long behind = owned_moved(false, owned), ahead = owned_moved(true, owned);
  std::printf(
      "rank %d: %d owned; the bin moves %ld of them with the ghosts after them, %ld with those that "
      "sort first in front\n",
      comm.rank(), owned, behind, ahead);
  const long worst_behind = comm.max(behind), too_many = comm.sum(static_cast<long>(3 * ahead > owned));
  const long all_behind = comm.sum(behind), all_ahead = comm.sum(ahead);
  std::ofstream(out) << all_behind << " " << all_ahead << "\n";
  if (comm.size() == 1) return 0;
  if (worst_behind * 2 < owned) {
    std::fprintf(stderr,
                 "mpi_check: no rank's ghosts sort before its own particles: the case tests nothing\n");
    return 1;
  }
  if (3 * all_ahead > 2 * all_behind || (comm.size() == 2 && too_many)) {
    std::fprintf(stderr, "mpi_check: with ghosts in front the bin moves %ld owned particles (%ld without)\n",
                 all_ahead, all_behind);
    return 1;
  }
  return 0;
}

int run_case(const std::string& name, const std::string& out) {
  PhysicsOptions o;
  if (name == "pair_census") return pair_census(out);
  if (name == "front_ghosts") return front_ghosts(out);
  if (name == "neighbours") {  // periodic box, jittered, adaptive h
    Box<3> b;
    b.lo = {0, 0, 0}, b.extent = {1, 1, 1}, b.periodic = {true, true, true};
    return neighbours<3, WendlandC4<3>>(
        make_uniform_box<3>(b, 14, 1.0, 1.0, Placement::Jittered, 0.4, 5, 1.3), out);
  }
  if (name == "neighbours_walls") {  // periodic in x and y, walls in z
    Box<3> b;
    b.lo = {0, 0, 0}, b.extent = {1, 1, 1}, b.periodic = {true, true, false}, b.wall = {false, false, true};
    return neighbours<3, CubicSpline<3>>(
        make_uniform_box<3>(b, 14, 1.0, 1.0, Placement::Jittered, 0.4, 6, 1.2348), out);
  }
  if (name == "neighbours_slab") {  // walls; a dense layer the middle of three ranks holds alone
    Box<1> b;
    b.lo = {0.0}, b.extent = {1.0}, b.wall = {true};
    InitialConditions<1> ic{b};
    const int sparse = 60, dense = 60;
    for (int i = 0; i < sparse; ++i) {  // spacing 1/60 outside the layer
      const double x = (i + 0.5) / sparse;
      if (x > 0.44 && x < 0.48) continue;
      ic.add({x}, {0.0}, 1.0 / sparse, 1.0, 1.0, 1.2 / sparse);
    }
    for (int i = 0; i < dense; ++i)  // [0.45, 0.47]: 30x the density
      ic.add({0.45 + (i + 0.5) * 0.02 / dense}, {0.0}, 0.02 / dense, 1.0, 1.0, 1.2 * 0.02 / dense);
    return neighbours<1, CubicSpline<1>>(ic, out, true);
  }
  if (name == "sod1d" || name == "sod1d_steps") {  // walls at both ends
    ShockTubeSetup s;
    s.n_left = 200;
    auto ic = make_shock_tube<1>(s);
    o.individual_steps = name == "sod1d_steps";
    return run<1, CubicSpline<1>>(ic, o, 60, out, Cuts::Any, 0.05);
  }
  if (name == "shear2d") {  // periodic in x, walls in y, Balsara, Morris-Monaghan alpha
    Box<2> b;
    b.lo = {0, 0}, b.extent = {1, 1}, b.periodic = {true, false}, b.wall = {false, true};
    auto ic = make_uniform_box<2>(b, 40, 1.0, 1.0, Placement::Jittered, 0.4, 3, 1.5);
    jitter_velocities<2>(ic, 0.05, 1);
    for (std::size_t i = 0; i < ic.size(); ++i) ic.v[i][0] += 0.5 * std::sin(2 * M_PI * ic.x[i][1]);
    o.balsara = true;
    return run<2, WendlandC4<2>>(ic, o, 30, out);
  }
  if (name == "iad2d") {  // periodic, IAD gradients, SPHENIX conductivity switch
    Box<2> b;
    b.lo = {0, 0}, b.extent = {1, 1}, b.periodic = {true, true};
    auto ic = make_uniform_box<2>(b, 36, 1.0, 1.0, Placement::Jittered, 0.3, 4, 1.5);
    jitter_velocities<2>(ic, 0.3, 2);
    o.gradient = Gradient::IAD;
    o.conductivity_switch = ConductivitySwitch::Sphenix;
    return run<2, WendlandC4<2>>(ic, o, 25, out);
  }
  // a 2D blast at (0.5, 0.3) on individual steps with IAD gradients: a force pair reads the IAD
  // matrix of an inactive neighbour, which that neighbour sums over its own neighbours
  if (name == "blast2d_iad_steps") {
    Box<2> b;
    b.lo = {0, 0}, b.extent = {1, 1}, b.periodic = {true, true};
    auto ic = make_uniform_box<2>(b, 40, 1.0, 1e-5, Placement::Jittered, 0.2, 5, 1.5);
    double mass_hot = 0.0;
    auto hot = [&](std::size_t i) { return std::hypot(ic.x[i][0] - 0.5, ic.x[i][1] - 0.3) < 0.08; };
    for (std::size_t i = 0; i < ic.size(); ++i)
      if (hot(i)) mass_hot += ic.m[i];
    for (std::size_t i = 0; i < ic.size(); ++i)
      if (hot(i)) ic.P[i] = (5.0 / 3.0 - 1.0) * 1.0 / mass_hot * ic.rho[i];
    o.gradient = Gradient::IAD;
    o.individual_steps = true;
    return run<2, WendlandC4<2>>(ic, o, 0, out, Cuts::Any, 0.01, 2);
  }
  // periodic box, energy in the centre (_offcentre: at z = 0.25, inside the lower half that a
  // cut by particle count gives one of two ranks)
  if (name == "sedov3d" || name == "sedov3d_steps" || name == "sedov3d_offcentre_steps") {
    Box<3> b;
    b.lo = {0, 0, 0}, b.extent = {1, 1, 1}, b.periodic = {true, true, true};
    auto ic = make_uniform_box<3>(b, 16, 1.0, 1e-5, Placement::Lattice, 0.0, 1, 1.2348);
    const bool off = name == "sedov3d_offcentre_steps";
    const double centre[3] = {0.5, 0.5, off ? 0.25 : 0.5};
    auto hot = [&](std::size_t i) {
      double r2 = 0;
      for (int d = 0; d < 3; ++d) r2 += (ic.x[i][d] - centre[d]) * (ic.x[i][d] - centre[d]);
      return r2 < 0.1 * 0.1;
    };
    double mass_hot = 0.0;
    for (std::size_t i = 0; i < ic.size(); ++i)
      if (hot(i)) mass_hot += ic.m[i];
    for (std::size_t i = 0; i < ic.size(); ++i)
      if (hot(i)) ic.P[i] = (5.0 / 3.0 - 1.0) * 1.0 / mass_hot * ic.rho[i];
    o.kernel = KernelType::Cubic;
    o.eta = 1.2348;
    o.conductivity_switch = ConductivitySwitch::Sphenix;
    // _steps: individual time steps with the limiter (the blast wakes the cold gas across ranks)
    o.individual_steps = name != "sedov3d";
    return off ? run<3, CubicSpline<3>>(ic, o, 0, out, Cuts::Balanced, 0.02, 4)
               : run<3, CubicSpline<3>>(ic, o, 30, out, Cuts::Any, 0.01);
  }
  if (name ==
      "flow1d") {  // periodic, the gas gathers at x = 0.25, inside one domain: the domains must be cut again
    Box<1> b;
    b.lo = {0.0}, b.extent = {1.0}, b.periodic = {true};
    auto ic = make_uniform_box<1>(b, 400, 1.0, 0.1, Placement::Lattice, 0.0, 1, 1.2);
    for (std::size_t i = 0; i < ic.size(); ++i) ic.v[i] = {-0.5 * std::sin(2 * M_PI * (ic.x[i][0] - 0.25))};
    return run<1, CubicSpline<1>>(ic, o, 300, out, Cuts::Recut);
  }
  // a contact at x = 7/128 between dense gas and gas 19x sparser, at equal pressure and with
  // equal counts, so two ranks' cut falls on it: the sparse side's supports reach far into
  // domain cells of the other rank whose own supports are short (per-cell halo widths must
  // take the supports reaching into a cell, not only its own)
  if (name == "contact1d") {
    Box<1> b;
    b.lo = {0.0}, b.extent = {1.0}, b.wall = {true};
    InitialConditions<1> ic{b};
    const int n = 400;
    const double x_c = 7.0 / 128.0, dense = x_c / n, sparse = (1.0 - x_c) / n, m = 1e-4;
    for (int i = 0; i < 2 * n; ++i) {
      const bool left = i < n;
      const double dx = left ? dense : sparse;
      const double x = left ? (i + 0.5) * dense : x_c + (i - n + 0.5) * sparse;
      ic.add({x}, {0.05 * std::sin(40.0 * x)}, m, m / dx, 1.0, 1.2 * dx);
    }
    return run<1, CubicSpline<1>>(ic, o, 40, out);
  }
  if (name == "clump1d") {  // every particle in one domain cell: the other ranks hold none
    Box<1> b;
    b.lo = {0.0}, b.extent = {1.0}, b.wall = {true};
    InitialConditions<1> ic{b};
    const int n = 40;
    const double dx = 1e-3 / n;
    for (int i = 0; i < n; ++i)
      ic.add({0.3 + (i + 0.5) * dx}, {0.1 * std::sin(i)}, 1.0 * dx, 1.0, 1.0, 1.5 * dx);
    return run<1, CubicSpline<1>>(ic, o, 20, out);
  }
  std::fprintf(stderr, "mpi_check: unknown case '%s'\n", name.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CommSession mpi(argc, argv);
  KokkosArgs args(argc, argv);
  Kokkos::ScopeGuard guard(args.argc(), args.argv());
  if (args.argc() != 3) {
    std::fprintf(stderr, "usage: mpi_check CASE OUT\n");
    return 2;
  }
  try {
    return run_case(args.argv()[1], args.argv()[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpi_check: rank %d: %s\n", Comm::world().rank(), e.what());
    Comm::world().abort(1);
  }
}
