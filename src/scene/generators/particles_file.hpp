#pragma once
// Scene kind "particles_file": initial conditions from an HDF5 particle file
// in the GADGET/SWIFT layout (io/particle_file.hpp), read in slabs straight
// into the run's particle storage and checked on the way in: a bad file
// stops with one line naming the file and the defect, before anything is
// written.
//
//   [initial] file = "ics.hdf5"   (relative to the scene file)
//             shift = [..]        (added to every position; default: the
//                                  scene box's lower corner minus the file's,
//                                  BoxLowerCorner or 0, so SWIFT's [0, L)
//                                  boxes land in a centred scene box)
//   [box]     lo, hi (default: the file's box), boundary (default: the file's
//             BoxBoundary, which ksph writes, else periodic)
//   [analysis] solution = "none" | "shock_tube" | "sedov_blast": compare the
//             end state with that kind's exact solution (its [initial] keys)
//
// Thermal state, by formulation: energy takes InternalEnergy, else Density +
// Pressure, else Entropies + Density; entropy takes Density + Pressure, else
// InternalEnergy + Density, else Entropies. Masses or MassTable[0];
// SmoothingLength if present (a first guess: h is solved as usual), else one
// from the local number density; ParticleIDs (any integer type) else 1..N.
// SWIFT's output names (InternalEnergies, Densities, Pressures,
// SmoothingLengths) are read where the GADGET names are missing.
// Positions outside the box are wrapped on periodic axes and refused on the
// others; duplicate ids and particles on one position are refused.
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "core/particle_set.hpp"
#include "io/particle_file.hpp"
#include "neighbors/cell_list.hpp"
#include "physics/eos.hpp"
#include "scene/box_keys.hpp"
#include "scene/generators/blasts.hpp"
#include "scene/generators/shock_tube_scene.hpp"
#include "scene/scene.hpp"

namespace ksph {

// What a loader kind gives the run: the particles (none when only the box
// was asked for, on a restart), the box and the file's /Units.
template <int Dim>
struct LoadedParticles {
  ParticleSet<Dim> particles;
  Box<Dim> box;
  UnitAttributes units;
  bool loaded = false;
};

namespace detail {

inline std::string resolve_next_to(const SceneDoc& doc, const std::string& file) {
  namespace fs = std::filesystem;
  if (fs::path(file).is_absolute()) return file;
  const fs::path scene(doc.file());
  return fs::exists(scene) ? (scene.parent_path() / file).string() : file;
}

// A progress line for long reads (stderr, every 2 s).
struct ReadProgress {
  std::string file;
  std::size_t total, done = 0, fields;
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  void add(std::size_t rows) {
    done += rows;
    const auto now = std::chrono::steady_clock::now();
    if (total < 1000000 || std::chrono::duration<double>(now - last).count() < 2.0) return;
    last = now;
    std::fprintf(stderr, "ksph: reading %s: %.0f %% of %zu particles\n", file.c_str(),
                 100.0 * static_cast<double>(done) / static_cast<double>(total * fields), total);
  }
};

// The first guess of h where the file gives none: eta times the local
// spacing, (cell volume / particles in the cell)^(1/d), on a grid of about
// 2^d particles per cell.
template <int Dim, class Space>
void estimate_h(ParticleSet<Dim, Space>& ps, const Box<Dim>& box, double eta) {
  const std::size_t n = ps.size();
  CellList<Dim, Space> cells;
  const double spacing = std::pow(box.volume() / static_cast<double>(n), 1.0 / Dim);
  double width = 2.0 * spacing;
  for (int d = 0; d < Dim; ++d)
    if (box.periodic[d]) width = std::min(width, 0.5 * box.extent[d]);
  cells.build(make_cell_grid(box, width, n, 1), ps.position(), n);
  const CellGrid<Dim> g = cells.grid();
  double cell_volume = 1.0;
  for (int d = 0; d < Dim; ++d) cell_volume *= g.extent[d] / g.n[d];
  const auto counts = cells.counts();
  const auto cell_of = cells.cell_index();
  const auto h = ps.scalar(Scalar::SmoothingLength);
  Kokkos::parallel_for(
      "ksph::ics::estimate_h", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
        const double per = cell_volume / counts(cell_of(i));
        h(i) = static_cast<Real>(eta * math::pow(per, 1.0 / Dim));
      });
}

}  // namespace detail

namespace detail {

template <int Dim>
LoadedParticles<Dim> load_particles(SceneDoc& doc, const Scene& scene, const std::string& header_of) {
  using Space = Kokkos::DefaultExecutionSpace;
  const std::string key = "initial.file";
  if (!doc.has(key))
    throw SceneError(doc.file() + ": key 'initial.file' is required (the particle file to read)");
  const std::string path =
      header_of.empty() ? detail::resolve_next_to(doc, doc.get_string(key, "")) : header_of;
  auto bad = [&](const std::string& what) -> SceneError {
    return SceneError(header_of.empty() ? doc.where(key) + path + ": " + what : path + ": " + what);
  };
  std::unique_ptr<ParticleFile> f;
  try {
    f = std::make_unique<ParticleFile>(path);
  } catch (const std::exception& e) {
    throw SceneError(header_of.empty() ? doc.where(key) + e.what() : e.what());
  }
  const ParticleFileHeader& hd = f->header();
  if (hd.dimension && *hd.dimension != Dim)
    throw bad("the file's Dimension is " + std::to_string(*hd.dimension) + ", the scene's " +
              std::to_string(Dim));
  std::array<double, Dim> lo{}, hi{};
  for (int d = 0; d < Dim; ++d)
    lo[d] = hd.origin[d], hi[d] = hd.origin[d] + (hd.box_size ? (*hd.box_size)[d] : 0.0);
  if (!hd.box_size && !(doc.has("box.lo") && doc.has("box.hi")))
    throw bad("the file has no /Header BoxSize: give the box in the scene ([box] lo and hi)");
  LoadedParticles<Dim> out;
  std::vector<std::string> boundary{"periodic"};
  if (hd.boundary.size() == static_cast<std::size_t>(Dim)) boundary = hd.boundary;
  out.box = read_box<Dim>(doc, lo, hi, boundary);
  out.units = hd.units;
  std::array<double, Dim> shift_default{};
  for (int d = 0; d < Dim; ++d) shift_default[d] = out.box.lo[d] - hd.origin[d];
  const auto shift = read_axes<Dim>(doc, "initial.shift", shift_default);
  // the analysis' own keys are read now, so that check_all_used knows them
  // (analysis.solution itself was read with the scene: its method_kind)
  const std::string& solution = scene.method_kind;
  if (solution == "shock_tube") {
    read_shock_tube(doc, scene);
    doc.get_doubles("analysis.l1_range", {});
  } else if (solution == "sedov_blast") {
    doc.get_double("initial.rho", 1.0), doc.get_double("initial.energy", 1.0);
  }
  if (!header_of.empty()) return out;  // a restart: the particles come from the snapshot

  const std::size_t n = hd.count;
  if (n == 0) throw bad("/PartType0 holds no particles (NumPart_Total[0] is 0)");
  // GADGET's and ksph's names, or SWIFT's output names (a SWIFT snapshot as initial conditions)
  auto named = [&](const char* name, const char* swift) {
    return f->has(name) || !f->has(swift) ? std::string(name) : std::string(swift);
  };
  const std::string kU = named("InternalEnergy", "InternalEnergies"), kRho = named("Density", "Densities"),
                    kP = named("Pressure", "Pressures"), kH = named("SmoothingLength", "SmoothingLengths");
  if (!f->has("Coordinates")) throw bad("no dataset /PartType0/Coordinates");
  const PhysicsOptions& opt = scene.physics;
  const Eos eos = Eos::from(opt);
  const bool has_u = f->has(kU), has_rho = f->has(kRho), has_P = f->has(kP), has_A = f->has("Entropies");
  // which fields give the thermal state (see the header comment)
  enum class From { None, U, RhoP, URho, ARho, A } from = From::None;
  if (opt.formulation == Formulation::Energy)
    from = has_u ? From::U : (has_rho && has_P ? From::RhoP : (has_A && has_rho ? From::ARho : From::None));
  else if (opt.formulation == Formulation::Entropy)
    from = has_rho && has_P ? From::RhoP : (has_u && has_rho ? From::URho : (has_A ? From::A : From::None));
  if (opt.formulation != Formulation::Isothermal && from == From::None)
    throw bad(std::string("no thermal state for the ") + formulation_name(opt.formulation) +
              " formulation: give InternalEnergy, Density + Pressure, or Entropies" +
              (opt.formulation == Formulation::Energy ? " + Density" : ""));
  if (!f->has("Masses") && !(hd.mass_table > 0.0))
    throw bad("no /PartType0/Masses and no positive /Header MassTable[0]");
  try {  // (closed below: any HDF5 failure from here on names the file)
    const int xcols = f->columns("Coordinates");
    if (xcols < Dim)
      throw bad("/PartType0/Coordinates has " + std::to_string(xcols) + " columns, the scene is " +
                std::to_string(Dim) + "D");
    const bool has_v = f->has("Velocities");
    const int vcols = has_v ? f->columns("Velocities") : 0;
    if (has_v && vcols < Dim)
      throw bad("/PartType0/Velocities has " + std::to_string(vcols) + " columns, the scene is " +
                std::to_string(Dim) + "D");
    for (const std::string& name :
         {std::string("Masses"), kH, kU, kRho, kP, std::string("Entropies"), std::string("ParticleIDs")})
      if (f->has(name) && f->columns(name) != 1)
        throw bad("/PartType0/" + name + " must have one value per particle");

    ParticleSet<Dim, Space> ps(n, opt.required_fields());
    auto hid = Kokkos::create_mirror_view(ps.ids());
    auto hx = Kokkos::create_mirror_view(ps.position());
    auto hv = Kokkos::create_mirror_view(ps.velocity());
    auto hm = Kokkos::create_mirror_view(ps.mass());
    auto hh = Kokkos::create_mirror_view(ps.scalar(Scalar::SmoothingLength));
    const bool thermal = opt.formulation != Formulation::Isothermal;
    const Scalar tfield = opt.formulation == Formulation::Energy ? Scalar::InternalEnergy : Scalar::Entropy;
    auto ht = thermal ? Kokkos::create_mirror_view(ps.scalar(tfield)) : decltype(hh)();
    const bool given_h = f->has(kH);
    detail::ReadProgress progress{path, n, 0, 6};
    constexpr std::size_t kSlab = std::size_t(1) << 20;
    std::vector<double> a, b, first_row;
    std::vector<std::uint64_t> ids;
    auto id_of = [&](std::size_t i) { return static_cast<unsigned long long>(hid(i)); };
    auto value_error = [&](const char* field, std::size_t i, double v, const char* expected) -> SceneError {
      std::ostringstream s;
      s << "/PartType0/" << field << " of particle " << i << " (id " << id_of(i) << ") is " << v
        << " (expected " << expected << ")";
      return bad(s.str());
    };
    for (std::size_t first = 0; first < n; first += kSlab) {  // ids first: the messages name them
      const std::size_t rows = std::min(kSlab, n - first);
      if (f->has("ParticleIDs")) {
        f->read_rows("ParticleIDs", first, rows, ids);
        for (std::size_t k = 0; k < rows; ++k) hid(first + k) = ids[k];
      } else {
        for (std::size_t k = 0; k < rows; ++k) hid(first + k) = first + k + 1;
      }
      progress.add(rows);
    }
    std::size_t outside = 0, wrapped = 0, first_outside = n;
    for (std::size_t first = 0; first < n; first += kSlab) {
      const std::size_t rows = std::min(kSlab, n - first);
      f->read_rows("Coordinates", first, rows, a);
      if (first == 0) first_row.assign(a.begin(), a.begin() + xcols);
      for (std::size_t k = 0; k < rows; ++k) {
        const std::size_t i = first + k;
        for (int d = 0; d < xcols; ++d) {
          const double x = a[k * xcols + d];
          if (!std::isfinite(x)) throw value_error("Coordinates", i, x, "finite");
          if (d >= Dim && x != first_row[d]) {  // a column beyond the scene's dimension must be constant
            std::ostringstream s;
            s << "/PartType0/Coordinates: particles differ along axis " << d << " (particle " << i << ", id "
              << id_of(i) << "), but the scene is " << Dim << "D";
            throw bad(s.str());
          }
          if (d >= Dim) continue;
          double y = x + shift[d];
          const double lo_d = out.box.lo[d], hi_d = out.box.hi(d);
          if (y < lo_d || y >= hi_d) {
            if (out.box.periodic[d]) {
              y = lo_d + (y - lo_d) - out.box.extent[d] * std::floor((y - lo_d) / out.box.extent[d]);
              if (y >= hi_d || y < lo_d) y = lo_d;
              ++wrapped;
            } else if (y != hi_d) {
              if (outside++ == 0) first_outside = i;
            }
          }
          hx(i, d) = y;
        }
      }
      progress.add(rows);
    }
    if (outside > 0) {
      std::ostringstream s;
      s << outside << " positions lie outside the box on a non-periodic axis (the first: particle "
        << first_outside << ", id " << id_of(first_outside)
        << "); move them with initial.shift or widen [box]";
      throw bad(s.str());
    }
    if (wrapped > 0)
      std::fprintf(stderr, "ksph: %s: wrapped %zu coordinates into the periodic box\n", path.c_str(),
                   wrapped);
    for (std::size_t first = 0; first < n; first += kSlab) {
      const std::size_t rows = std::min(kSlab, n - first);
      if (has_v) f->read_rows("Velocities", first, rows, a);
      for (std::size_t k = 0; k < rows; ++k)
        for (int d = 0; d < Dim; ++d) {
          const double v = has_v ? a[k * vcols + d] : 0.0;
          if (!std::isfinite(v)) throw value_error("Velocities", first + k, v, "finite");
          hv(first + k, d) = static_cast<Real>(v);
        }
      if (f->has("Masses")) f->read_rows("Masses", first, rows, a);
      for (std::size_t k = 0; k < rows; ++k) {
        const double m = f->has("Masses") ? a[k] : hd.mass_table;
        if (!(std::isfinite(m) && m > 0.0)) throw value_error("Masses", first + k, m, "finite and > 0");
        hm(first + k) = static_cast<Real>(m);
      }
      if (given_h) f->read_rows(kH, first, rows, a);
      for (std::size_t k = 0; k < rows; ++k) {
        double h = opt.smoothing == SmoothingMode::Fixed ? opt.h_fixed : (given_h ? a[k] : 1.0);
        if (given_h && !(std::isfinite(a[k]) && a[k] > 0.0))
          throw value_error(kH.c_str(), first + k, a[k], "finite and > 0");
        hh(first + k) = static_cast<Real>(h);
      }
      if (thermal) {
        const std::string fa_name =
            from == From::U || from == From::URho ? kU : (from == From::RhoP ? kP : std::string("Entropies"));
        const char* fa = fa_name.c_str();
        f->read_rows(fa_name, first, rows, a);
        if (from == From::RhoP || from == From::URho || from == From::ARho)
          f->read_rows(kRho, first, rows, b);
        for (std::size_t k = 0; k < rows; ++k) {
          const std::size_t i = first + k;
          const double q = a[k];
          if (!(std::isfinite(q) && q >= 0.0)) throw value_error(fa, i, q, "finite and >= 0");
          double rho = 0.0;
          if (!b.empty() && from != From::U && from != From::A) {
            rho = b[k];
            if (!(std::isfinite(rho) && rho > 0.0)) throw value_error(kRho.c_str(), i, rho, "finite and > 0");
          }
          double t = q;  // the formulation's own variable as the file gives it
          if (from == From::RhoP) t = eos.thermal_from_pressure(rho, q);
          if (from == From::ARho) t = q * std::pow(rho, opt.gamma - 1.0) / (opt.gamma - 1.0);
          if (from == From::URho) t = (opt.gamma - 1.0) * q / std::pow(rho, opt.gamma - 1.0);
          ht(i) = static_cast<Real>(t);
        }
      }
      progress.add(4 * rows);
    }
    // duplicate ids
    {
      std::vector<std::uint64_t> sorted(n);
      for (std::size_t i = 0; i < n; ++i) sorted[i] = hid(i);
      std::sort(sorted.begin(), sorted.end());
      const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
      if (dup != sorted.end())
        throw bad("ParticleIDs: id " + std::to_string(*dup) + " appears more than once");
    }
    // two particles on one position
    {
      std::vector<std::uint32_t> order(n);
      std::iota(order.begin(), order.end(), 0u);
      auto less = [&](std::uint32_t p, std::uint32_t q) {
        for (int d = 0; d < Dim; ++d)
          if (hx(p, d) != hx(q, d)) return hx(p, d) < hx(q, d);
        return false;
      };
      std::sort(order.begin(), order.end(), less);
      for (std::size_t k = 1; k < n; ++k)
        if (!less(order[k - 1], order[k])) {
          const auto p = std::min(order[k - 1], order[k]), q = std::max(order[k - 1], order[k]);
          std::ostringstream s;
          s << "particles " << p << " (id " << id_of(p) << ") and " << q << " (id " << id_of(q)
            << ") sit on one position (";
          for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << hx(p, d);
          s << ")";
          throw bad(s.str());
        }
    }
    Kokkos::deep_copy(ps.ids(), hid);
    Kokkos::deep_copy(ps.position(), hx);
    Kokkos::deep_copy(ps.velocity(), hv);
    Kokkos::deep_copy(ps.mass(), hm);
    Kokkos::deep_copy(ps.scalar(Scalar::SmoothingLength), hh);
    if (thermal) Kokkos::deep_copy(ps.scalar(tfield), ht);
    if (opt.has_alpha_field()) Kokkos::deep_copy(ps.scalar(Scalar::ViscosityAlpha), opt.alpha);
    if (!given_h && opt.smoothing == SmoothingMode::Adaptive)
      detail::estimate_h(ps, out.box, initial_eta(scene));
    out.particles = std::move(ps);
    out.loaded = true;
    return out;
  } catch (const SceneError&) {
    throw;
  } catch (const std::runtime_error& e) {  // the file's own messages name it; HDF5's do not
    const std::string what = e.what();
    throw what.rfind(path, 0) == 0 ? SceneError(what) : bad(what);
  }
}

}  // namespace detail

// Reads the [initial] file into a particle set with the scene's fields. With
// `header_of` given (a restart), only the box is set up, from that file's
// header. Any failure is a SceneError naming the file (exit status 2).
template <int Dim>
LoadedParticles<Dim> load_particles_file(SceneDoc& doc, const Scene& scene,
                                         const std::string& header_of = "") {
  try {
    return detail::load_particles<Dim>(doc, scene, header_of);
  } catch (const SceneError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw SceneError(std::string(header_of.empty() ? doc.get_string("initial.file", "") : header_of) + ": " +
                     e.what());
  }
}

// The analysis the scene asked for (analysis.solution), in the scene's coordinates.
template <int Dim>
AnalysisResult analyze_particles_file(SceneDoc& doc, const Scene& scene, const HostState<Dim>& st) {
  const std::string& solution = scene.method_kind;  // analysis.solution (scene/scene.hpp)
  if (solution == "shock_tube") return analyze_shock_tube<Dim>(doc, scene, st);
  if (solution == "sedov_blast" && Dim > 1) return analyze_sedov<Dim>(doc, scene, st);
  return {};
}

}  // namespace ksph
