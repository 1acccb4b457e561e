#pragma once
// `ksph run --write-initial FILE`: a scene's initial conditions as a particle
// file in the GADGET/SWIFT layout, before the solver touches them, so that a
// run from it (kind particles_file) starts from the same bits and another code
// can start from the same particles. /Header: BoxSize (per axis),
// BoxLowerCorner, Dimension, NumPart_ThisFile/_Total (+ HighWord), MassTable
// (zeros), Flag_Entropy_ICs = 0, NumFilesPerSnapshot = 1, Time = 0, ksph's
// BoxBoundary ("wall,periodic": the default of a particles_file scene's [box]);
// /PartType0: Coordinates (N x 3, double), Velocities, Masses,
// SmoothingLength, InternalEnergy, ParticleIDs (uint64) and, where the
// generator knows them, Density and Pressure (the states it aimed at). For
// SWIFT, whose boxes start at 0, shift by -BoxLowerCorner (its
// InitialConditions:shift parameter).
#include <string>
#include <vector>

#include "core/particle_set.hpp"
#include "io/gadget_header.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_file.hpp"
#include "io/particle_file.hpp"
#include "physics/eos.hpp"
#include "sim/host_copy.hpp"
#include "sim/initial_conditions.hpp"

namespace ksph {

// The columns of an initial-conditions file, on the host.
struct InitialColumns {
  std::size_t n = 0;
  std::vector<double> x[3], v[3], m, h, u, rho, P, A;  // empty: not written
  std::vector<ParticleId> ids;
};

// From a generator's initial conditions (u, or A, as upload() would set them).
template <int Dim>
InitialColumns initial_columns(const InitialConditions<Dim>& ic, const PhysicsOptions& opt) {
  InitialColumns c;
  c.n = ic.size();
  const Eos eos = Eos::from(opt);
  for (int d = 0; d < 3; ++d) c.x[d].assign(c.n, 0.0), c.v[d].assign(c.n, 0.0);
  for (std::size_t i = 0; i < c.n; ++i) {
    for (int d = 0; d < Dim; ++d) c.x[d][i] = ic.x[i][d], c.v[d][i] = ic.v[i][d];
    c.m.push_back(ic.m[i]);
    c.h.push_back(opt.smoothing == SmoothingMode::Fixed ? opt.h_fixed : ic.h[i]);
    c.rho.push_back(ic.rho[i]);
    c.P.push_back(ic.P[i]);
    const double t = eos.thermal_from_pressure(ic.rho[i], ic.P[i]);  // u or A, as upload() sets it
    c.u.push_back(opt.formulation == Formulation::Energy ? t : eos.internal_energy(ic.rho[i], t));
    c.ids.push_back(i + 1);
  }
  return c;
}

// From particles read before (the thermal variable the run holds).
template <int Dim, class Space>
InitialColumns initial_columns(const ParticleSet<Dim, Space>& ps) {
  InitialColumns c;
  c.n = ps.size();
  for (int d = 0; d < 3; ++d) {
    c.x[d] = d < Dim ? host_component(ps, Vector::Position, d) : std::vector<double>(c.n, 0.0);
    c.v[d] = d < Dim ? host_component(ps, Vector::Velocity, d) : std::vector<double>(c.n, 0.0);
  }
  c.m = host_scalar(ps, Scalar::Mass);
  c.h = host_scalar(ps, Scalar::SmoothingLength);
  if (ps.has(Scalar::InternalEnergy)) c.u = host_scalar(ps, Scalar::InternalEnergy);
  if (ps.has(Scalar::Entropy)) c.A = host_scalar(ps, Scalar::Entropy);
  c.ids = host_ids(ps);
  return c;
}

template <int Dim>
void write_initial_file(const std::string& path, const InitialColumns& c, const Box<Dim>& box,
                        const UnitAttributes& units) {
  const std::string tmp = path + ".tmp";
  try {
    h5::Handle file(h5::create_file(tmp), H5Fclose, "create " + tmp);
    {
      h5::Handle header(H5Gcreate2(file.id(), "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                        "create /Header");
      write_gadget_header<Dim>(header.id(), box, c.n, 0.0);
    }
    write_units(file.id(), units);
    injected_fault("initial", path);
    h5::Handle part(H5Gcreate2(file.id(), "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                    "create /PartType0");
    auto rows3 = [&](const std::vector<double>(&col)[3]) {
      std::vector<double> data(3 * c.n);
      for (std::size_t i = 0; i < c.n; ++i)
        for (int d = 0; d < 3; ++d) data[3 * i + d] = col[d][i];
      return data;
    };
    h5::write_dataset<double>(part.id(), "Coordinates", rows3(c.x), c.n, 3);
    h5::write_dataset<double>(part.id(), "Velocities", rows3(c.v), c.n, 3);
    h5::write_dataset<double>(part.id(), "Masses", c.m, c.n, 1);
    h5::write_dataset<double>(part.id(), "SmoothingLength", c.h, c.n, 1);
    if (!c.u.empty()) h5::write_dataset<double>(part.id(), "InternalEnergy", c.u, c.n, 1);
    if (!c.A.empty()) h5::write_dataset<double>(part.id(), "Entropies", c.A, c.n, 1);
    if (!c.rho.empty()) h5::write_dataset<double>(part.id(), "Density", c.rho, c.n, 1);
    if (!c.P.empty()) h5::write_dataset<double>(part.id(), "Pressure", c.P, c.n, 1);
    h5::write_dataset<std::uint64_t>(part.id(), "ParticleIDs",
                                     std::vector<std::uint64_t>(c.ids.begin(), c.ids.end()), c.n, 1);
    h5::check(H5Fflush(file.id(), H5F_SCOPE_LOCAL), "flush " + tmp);
    if (!file.close()) throw std::runtime_error("HDF5: cannot close " + tmp);
  } catch (const OutputError&) {
    std::remove(tmp.c_str());
    throw;
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw OutputError("cannot write " + path + ": " + e.what());
  }
  commit_file(tmp, path);
}

}  // namespace ksph
