#pragma once
// Reading a particle file in the GADGET/SWIFT HDF5 layout (what SWIFT's
// makeIC.py scripts, swiftsimio, pNbody and ksph's own snapshots write):
// /Header attributes, /PartType0 datasets read in slabs of rows, any integer
// or floating-point type converted by HDF5 on the way in, /Units carried as
// it is. Every failure is a std::runtime_error naming the file and what is
// wrong with it (the scene kind turns them into one-line input errors).
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "io/hdf5_file.hpp"

namespace ksph {

// The /Units group as it is: name -> values of each numeric attribute.
using UnitAttributes = std::vector<std::pair<std::string, std::vector<double>>>;

struct ParticleFileHeader {
  std::size_t count = 0;  // gas particles (PartType0)
  std::optional<int> dimension;
  std::optional<std::array<double, 3>> box_size;  // BoxSize, a scalar repeated on every axis
  std::array<double, 3> origin{};                 // BoxLowerCorner (ksph's snapshots), else 0
  double mass_table = 0.0;                        // MassTable[0] (0: a Masses dataset)
  double time = 0.0;
  std::vector<std::string> boundary;  // ksph's BoxBoundary, one per axis ("periodic", "wall", "open")
  UnitAttributes units;
};

// "a,b,c" <-> {"a", "b", "c"}
inline std::string join_boundary(const std::vector<std::string>& b) {
  std::string s;
  for (const auto& x : b) s += (s.empty() ? "" : ",") + x;
  return s;
}

class ParticleFile {
 public:
  explicit ParticleFile(const std::string& path) : path_(path) {
    h5::quiet_errors();
    if (H5Fis_hdf5(path.c_str()) <= 0) fail("not an HDF5 file (or it cannot be read)");
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0) fail("cannot open it as HDF5 (truncated or damaged?)");
    if (!h5::has_link(file_, "Header")) fail("no /Header group (expected the GADGET/SWIFT layout)");
    if (!h5::has_link(file_, "PartType0")) fail("no /PartType0 group (no gas particles)");
    header_ = H5Gopen2(file_, "Header", H5P_DEFAULT);
    part_ = H5Gopen2(file_, "PartType0", H5P_DEFAULT);
    if (header_ < 0 || part_ < 0) fail("cannot open /Header or /PartType0");
    read_header();
  }
  ParticleFile(const ParticleFile&) = delete;
  ParticleFile& operator=(const ParticleFile&) = delete;
  ~ParticleFile() {
    if (part_ >= 0) H5Gclose(part_);
    if (header_ >= 0) H5Gclose(header_);
    if (file_ >= 0) H5Fclose(file_);
  }

  const std::string& path() const { return path_; }
  const ParticleFileHeader& header() const { return h_; }
  bool has(const std::string& dataset) const { return h5::has_link(part_, dataset); }

  // Columns of a dataset of count() rows (1 for a vector of values), checked to be numbers.
  int columns(const std::string& name) const {
    Dataset d(*this, name);
    return d.cols;
  }

  // Rows [first, first + rows) of a dataset, as double (or uint64 for ids), row-major.
  template <class T>
  void read_rows(const std::string& name, std::size_t first, std::size_t rows, std::vector<T>& out) const {
    Dataset d(*this, name);
    out.resize(rows * static_cast<std::size_t>(d.cols));
    if (rows == 0) return;
    const hsize_t start[2] = {first, 0}, count[2] = {rows, static_cast<hsize_t>(d.cols)};
    h5::Handle fspace(H5Dget_space(d.set.id()), H5Sclose, "get dataspace");
    if (H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0)
      fail("cannot select rows of /PartType0/" + name);
    h5::Handle mspace(H5Screate_simple(d.rank, count, nullptr), H5Sclose, "create memory space");
    if (H5Dread(d.set.id(), h5::native_type<T>(), mspace.id(), fspace.id(), H5P_DEFAULT, out.data()) < 0)
      fail("cannot read /PartType0/" + name + " (rows " + std::to_string(first) + "..): truncated file?");
  }

  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(path_ + ": " + what); }

 private:
  struct Dataset {
    h5::Handle set;
    int rank = 1, cols = 1;
    Dataset(const ParticleFile& f, const std::string& name)
        : set(H5Dopen2(f.part_, name.c_str(), H5P_DEFAULT), H5Dclose, "open /PartType0/" + name) {
      h5::Handle type(H5Dget_type(set.id()), H5Tclose, "get the type of " + name);
      const H5T_class_t c = H5Tget_class(type.id());
      if (c != H5T_INTEGER && c != H5T_FLOAT)
        f.fail("/PartType0/" + name + " holds no numbers (expected an integer or floating-point dataset)");
      h5::Handle space(H5Dget_space(set.id()), H5Sclose, "get dataspace");
      rank = H5Sget_simple_extent_ndims(space.id());
      hsize_t dims[2] = {0, 1};
      if (rank < 1 || rank > 2) f.fail("/PartType0/" + name + " has " + std::to_string(rank) + " dimensions");
      H5Sget_simple_extent_dims(space.id(), dims, nullptr);
      cols = static_cast<int>(rank == 2 ? dims[1] : 1);
      if (dims[0] != f.h_.count)
        f.fail("/PartType0/" + name + " has " + std::to_string(dims[0]) + " rows, the header says " +
               std::to_string(f.h_.count) + " particles");
    }
  };

  bool has_attribute(hid_t obj, const char* name) const { return H5Aexists(obj, name) > 0; }
  template <class T>
  std::vector<T> attribute(const char* name) const {
    try {
      return h5::read_attribute<T>(header_, name);
    } catch (const std::exception&) {
      fail(std::string("cannot read /Header attribute ") + name + " as numbers");
    }
  }

  void read_header() {
    for (const char* need : {"NumPart_ThisFile", "NumPart_Total"})
      if (!has_attribute(header_, need)) fail(std::string("/Header has no ") + need);
    const auto total = attribute<std::uint64_t>("NumPart_Total");
    const auto here = attribute<std::uint64_t>("NumPart_ThisFile");
    if (total.empty() || here.empty()) fail("/Header NumPart_Total or NumPart_ThisFile is empty");
    std::uint64_t n = total[0];
    if (has_attribute(header_, "NumPart_Total_HighWord")) {
      const auto high = attribute<std::uint64_t>("NumPart_Total_HighWord");
      if (!high.empty()) n += high[0] << 32;
    }
    if (has_attribute(header_, "NumFilesPerSnapshot")) {
      const auto files = attribute<std::int64_t>("NumFilesPerSnapshot");
      if (!files.empty() && files[0] > 1)
        fail("one of " + std::to_string(files[0]) + " files of a snapshot: ksph reads single-file ICs");
    }
    if (here[0] != (n & 0xffffffffull) && here[0] != n)
      fail("NumPart_ThisFile (" + std::to_string(here[0]) + ") and NumPart_Total (" + std::to_string(n) +
           ") disagree");
    h_.count = static_cast<std::size_t>(n);
    if (has_attribute(header_, "Dimension"))
      h_.dimension = static_cast<int>(attribute<std::int64_t>("Dimension").at(0));
    if (has_attribute(header_, "BoxSize")) {
      const auto b = attribute<double>("BoxSize");
      if (b.empty()) fail("/Header BoxSize is empty");
      std::array<double, 3> s{};
      for (int d = 0; d < 3; ++d) s[d] = b.size() == 1 ? b[0] : b.at(std::min<std::size_t>(d, b.size() - 1));
      h_.box_size = s;
    }
    if (has_attribute(header_, "BoxLowerCorner")) {
      const auto o = attribute<double>("BoxLowerCorner");
      for (std::size_t d = 0; d < 3 && d < o.size(); ++d) h_.origin[d] = o[d];
    }
    if (has_attribute(header_, "MassTable")) {
      const auto m = attribute<double>("MassTable");
      if (!m.empty()) h_.mass_table = m[0];
    }
    if (has_attribute(header_, "Time")) h_.time = attribute<double>("Time").at(0);
    if (has_attribute(header_, "BoxBoundary")) {
      std::string b;
      try {
        b = h5::read_string_attribute(header_, "BoxBoundary");
      } catch (const std::exception&) {
        fail("cannot read /Header BoxBoundary as text");
      }
      for (std::size_t start = 0; start <= b.size();) {
        const std::size_t comma = std::min(b.find(',', start), b.size());
        h_.boundary.push_back(b.substr(start, comma - start));
        start = comma + 1;
      }
    }
    if (h5::has_link(file_, "Units")) read_units();
  }

  void read_units() {
    h5::Handle units(H5Gopen2(file_, "Units", H5P_DEFAULT), H5Gclose, "open /Units");
    H5O_info_t info;
#if H5_VERSION_GE(1, 12, 0)
    H5Oget_info3(units.id(), &info, H5O_INFO_NUM_ATTRS);
#else
    H5Oget_info(units.id(), &info);
#endif
    for (hsize_t k = 0; k < info.num_attrs; ++k) {
      h5::Handle attr(
          H5Aopen_by_idx(units.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
          "open a /Units attribute");
      char name[256] = {};
      H5Aget_name(attr.id(), sizeof name, name);
      h5::Handle type(H5Aget_type(attr.id()), H5Tclose, "get a /Units attribute type");
      const H5T_class_t c = H5Tget_class(type.id());
      if (c != H5T_INTEGER && c != H5T_FLOAT) continue;  // numbers only
      h_.units.emplace_back(name, h5::read_attribute<double>(units.id(), name));
    }
  }

  std::string path_;
  hid_t file_ = -1, header_ = -1, part_ = -1;
  ParticleFileHeader h_;
};

// Writes /Units (as read by ParticleFile) into an open file.
inline void write_units(hid_t file, const UnitAttributes& units) {
  if (units.empty()) return;
  h5::Handle g(H5Gcreate2(file, "Units", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "create /Units");
  for (const auto& [name, values] : units) h5::write_attribute<double>(g.id(), name, values);
}

}  // namespace ksph
