#pragma once
// HDF5 snapshots in the layout SWIFT and GADGET tools read: /Header with the
// GADGET attributes, /PartType0 with one dataset per attribute (vectors N x 3,
// zeros in unused dimensions). Every allocated attribute is written, in memory
// order, so a snapshot is also a bitwise restart point. Written to a temporary
// name, checked through close, fsync'ed and renamed (io/output_file.hpp): an
// interrupted run or a full disk never leaves a truncated snapshot under a
// final name, and a failed write removes its temporary file.
//
// On several ranks with parallel HDF5 (parallel/hdf5_ranks.hpp) every rank
// writes its own particles as rows of the same datasets, rank after rank, in
// collective writes; rank 0 commits the file once every rank has closed it.
#include <cerrno>
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "io/gadget_header.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_file.hpp"
#include "io/particle_file.hpp"
#include "parallel/comm.hpp"
#include "physics/eos.hpp"
#include "sim/host_copy.hpp"

namespace ksph {

struct SnapshotInfo {
  double time = 0;
  long step = 0;
  double last_dt = 0;
  std::string scene_text;
  std::string scene_name;
  std::string scene_overrides;  // the --set assignments, one per line
  UnitAttributes units;         // the initial conditions' /Units, carried unchanged
};

struct SnapshotField {
  std::string name;
  bool vector;
};

// The datasets a snapshot of this particle set holds (for XDMF).
template <int Dim, class Space>
std::vector<SnapshotField> snapshot_fields(const ParticleSet<Dim, Space>& ps) {
  std::vector<SnapshotField> f;
  for (int v = 0; v < kVectorCount; ++v)
    if (ps.has(static_cast<Vector>(v))) f.push_back({std::string(kVectorNames[v]), true});
  for (int s = 0; s < kScalarCount; ++s)
    if (ps.has(static_cast<Scalar>(s))) f.push_back({std::string(kScalarNames[s]), false});
  if (!ps.has(Scalar::InternalEnergy)) f.push_back({"InternalEnergy", false});
  f.push_back({"ParticleIDs", false});
  return f;
}

namespace detail {

// The system's cause of a failed HDF5 write, where it is one a user can act on.
inline std::string disk_cause(int e) {
  return e == ENOSPC || e == EDQUOT || e == EIO || e == EROFS || e == EFBIG || e == EACCES ? errno_text(e)
                                                                                           : "";
}

template <int Dim, class Space>
void write_snapshot_file(const std::string& path, const std::string& tmp, const ParticleSet<Dim, Space>& ps,
                         const Box<Dim>& box, const PhysicsOptions& opt, const SnapshotInfo& info,
                         const std::string& fault_kind, const Comm* ranks) {
  const std::size_t n = ps.size();
  h5::RowSlab slab = h5::RowSlab::whole(n);
  if (ranks) {
    slab.first = static_cast<hsize_t>(ranks->sum_before(static_cast<long>(n)));
    slab.total = static_cast<hsize_t>(ranks->sum(static_cast<long>(n)));
  }
  h5::Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "create transfer list");
  if (ranks) h5::write_collectively(transfer.id());
  slab.transfer = transfer.id();
  h5::Handle file(h5::create_file(tmp, ranks != nullptr), H5Fclose, "create " + tmp);
  {
    {
      h5::Handle header(H5Gcreate2(file.id(), "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                        "create /Header");
      const hid_t g = header.id();
      write_gadget_header<Dim>(g, box, slab.total, info.time);
      h5::write_attribute<double>(g, "Redshift", 0.0);
      h5::write_attribute<double>(g, "Omega0", 0.0);
      h5::write_attribute<double>(g, "OmegaLambda", 0.0);
      h5::write_attribute<double>(g, "HubbleParam", 1.0);
      h5::write_attribute<int>(g, "Flag_DoublePrecision", 1);
      h5::write_attribute<std::int64_t>(g, "Step", info.step);
      h5::write_attribute<double>(g, "LastTimeStep", info.last_dt);
      h5::write_string_attribute(g, "Scene", info.scene_text);
      h5::write_string_attribute(g, "SceneName", info.scene_name);
      h5::write_string_attribute(g, "SceneOverrides", info.scene_overrides);
    }
    write_units(file.id(), info.units);
    injected_fault(fault_kind, path);  // tests: fail with the header written, the data not
    h5::Handle part(H5Gcreate2(file.id(), "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                    "create /PartType0");
    for (int v = 0; v < kVectorCount; ++v) {
      if (!ps.has(static_cast<Vector>(v))) continue;
      std::vector<double> data(3 * n, 0.0);
      for (int d = 0; d < Dim; ++d) {
        const auto c = host_component(ps, static_cast<Vector>(v), d);
        for (std::size_t i = 0; i < n; ++i) data[3 * i + d] = c[i];
      }
      h5::write_rows<double>(part.id(), std::string(kVectorNames[v]), data, slab, 3);
    }
    // The step ends with the corrected u (or A); pressure is written from it,
    // so P = EOS(rho, u) holds in the file (the solver recomputes P anyway).
    const Eos eos = Eos::from(opt);
    const auto rho = host_scalar(ps, Scalar::Density);
    const auto thermal =
        ps.has(Scalar::InternalEnergy)
            ? host_scalar(ps, Scalar::InternalEnergy)
            : (ps.has(Scalar::Entropy) ? host_scalar(ps, Scalar::Entropy) : std::vector<double>(n, 0.0));
    for (int s = 0; s < kScalarCount; ++s) {
      if (!ps.has(static_cast<Scalar>(s))) continue;
      auto values = host_scalar(ps, static_cast<Scalar>(s));
      if (static_cast<Scalar>(s) == Scalar::Pressure)
        for (std::size_t i = 0; i < n; ++i) values[i] = eos.pressure(rho[i], thermal[i]);
      h5::write_rows<double>(part.id(), std::string(kScalarNames[s]), values, slab, 1);
    }
    if (!ps.has(Scalar::InternalEnergy)) {  // derived for the entropy and isothermal formulations
      std::vector<double> u(n);
      for (std::size_t i = 0; i < n; ++i) u[i] = eos.internal_energy(rho[i], thermal[i]);
      h5::write_rows<double>(part.id(), "InternalEnergy", u, slab, 1);
    }
    const auto ids = host_ids(ps);
    h5::write_rows<std::uint64_t>(part.id(), "ParticleIDs",
                                  std::vector<std::uint64_t>(ids.begin(), ids.end()), slab, 1);
  }
  // HDF5 may hold data and metadata in its caches until here: flush and close are checked too
  h5::check(H5Fflush(file.id(), H5F_SCOPE_LOCAL), "flush " + tmp);
  if (!file.close()) throw std::runtime_error("HDF5: cannot close " + tmp);
}

}  // namespace detail

// ranks: every rank of a distributed run writes its particles into this one
// file together (every rank calls it); nullptr: this process writes them all.
template <int Dim, class Space>
void write_snapshot(const std::string& path, const ParticleSet<Dim, Space>& ps, const Box<Dim>& box,
                    const PhysicsOptions& opt, const SnapshotInfo& info,
                    const std::string& fault_kind = "snapshot", const Comm* ranks = nullptr) {
  if (ranks && !ranks->distributed()) ranks = nullptr;
  const std::string tmp = path + ".tmp";
  std::string error;
  try {
    errno = 0;
    detail::write_snapshot_file(path, tmp, ps, box, opt, info, fault_kind, ranks);
  } catch (const OutputError& e) {
    error = e.what();
  } catch (const std::exception& e) {
    error = "cannot write " + path + ": " + e.what() + detail::disk_cause(errno);
  }
  // Every rank learns whether any rank failed (and all have closed the file
  // before rank 0 renames it).
  const bool failed = ranks ? ranks->any(!error.empty()) : !error.empty();
  const bool names_files = !ranks || ranks->root();
  if (failed) {
    if (names_files) std::remove(tmp.c_str());
    throw OutputError(error.empty() ? "cannot write " + path + ": another rank's write failed" : error,
                      ranks != nullptr);
  }
  if (names_files) commit_file(tmp, path);
}

// Reads a snapshot back into a particle set allocated with the physics' fields.
template <int Dim, class Space>
void read_snapshot(const std::string& path, ParticleSet<Dim, Space>& ps, SnapshotInfo& info) {
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  h5::Handle header(H5Gopen2(file.id(), "Header", H5P_DEFAULT), H5Gclose, "open /Header in " + path);
  info.time = h5::read_attribute<double>(header.id(), "Time").at(0);
  info.step = static_cast<long>(h5::read_attribute<std::int64_t>(header.id(), "Step").at(0));
  info.last_dt = h5::read_attribute<double>(header.id(), "LastTimeStep").at(0);
  info.scene_text = h5::read_string_attribute(header.id(), "Scene");
  h5::Handle part(H5Gopen2(file.id(), "PartType0", H5P_DEFAULT), H5Gclose, "open /PartType0 in " + path);
  const std::size_t n = ps.size();
  auto need = [&](const std::string& name) {
    if (!h5::has_link(part.id(), name)) throw std::runtime_error(path + ": no dataset /PartType0/" + name);
  };
  for (int v = 0; v < kVectorCount; ++v) {
    if (!ps.has(static_cast<Vector>(v))) continue;
    const std::string name(kVectorNames[v]);
    need(name);
    const auto data = h5::read_dataset<double>(part.id(), name);
    if (data.size() != 3 * n) throw std::runtime_error(path + ": /PartType0/" + name + " has the wrong size");
    for (int d = 0; d < Dim; ++d) {
      std::vector<double> c(n);
      for (std::size_t i = 0; i < n; ++i) c[i] = data[3 * i + d];
      set_component(ps, static_cast<Vector>(v), d, c);
    }
  }
  for (int s = 0; s < kScalarCount; ++s) {
    if (!ps.has(static_cast<Scalar>(s))) continue;
    const std::string name(kScalarNames[s]);
    need(name);
    const auto data = h5::read_dataset<double>(part.id(), name);
    if (data.size() != n) throw std::runtime_error(path + ": /PartType0/" + name + " has the wrong size");
    auto h = Kokkos::create_mirror_view(ps.scalar(static_cast<Scalar>(s)));
    for (std::size_t i = 0; i < n; ++i) h(i) = data[i];
    Kokkos::deep_copy(ps.scalar(static_cast<Scalar>(s)), h);
  }
  const auto ids = h5::read_dataset<std::uint64_t>(part.id(), "ParticleIDs");
  auto h = Kokkos::create_mirror_view(ps.ids());
  for (std::size_t i = 0; i < n; ++i) h(i) = ids.at(i);
  Kokkos::deep_copy(ps.ids(), h);
}

// Time and particle count of a snapshot (the count allocates before read_snapshot).
inline std::pair<double, std::size_t> snapshot_time_and_count(const std::string& path) {
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  h5::Handle header(H5Gopen2(file.id(), "Header", H5P_DEFAULT), H5Gclose, "open /Header in " + path);
  return {h5::read_attribute<double>(header.id(), "Time").at(0),
          h5::read_attribute<std::uint32_t>(header.id(), "NumPart_Total").at(0)};
}

// The scene text and the --set assignments a snapshot was made with.
inline std::pair<std::string, std::vector<std::string>> snapshot_scene(const std::string& path) {
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  h5::Handle header(H5Gopen2(file.id(), "Header", H5P_DEFAULT), H5Gclose, "open /Header in " + path);
  std::vector<std::string> sets;
  std::istringstream lines(h5::read_string_attribute(header.id(), "SceneOverrides"));
  for (std::string l; std::getline(lines, l);)
    if (!l.empty()) sets.push_back(l);
  return {h5::read_string_attribute(header.id(), "Scene"), sets};
}

}  // namespace ksph
