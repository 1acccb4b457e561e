#pragma once
// A thin RAII layer over the HDF5 C API: files, groups, attributes, datasets.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallel/hdf5_ranks.hpp"

namespace ksph::h5 {

// HDF5 1.10's exit handler crashes on a file whose close failed (a full disk:
// the close cannot write the metadata). ksph closes every file it opens
// itself, so the handler has nothing to do; it is switched off before HDF5
// starts (at static initialisation).
inline const bool kNoExitHandler = H5dont_atexit() >= 0;

class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: cannot " + what);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t id() const { return id_; }
  // Closes now and says whether HDF5 could (a file's close writes its metadata).
  bool close() {
    const herr_t status = id_ >= 0 ? close_(id_) : 0;
    id_ = -1;
    return status >= 0;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

inline void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: cannot " + what);
}

// ksph reports HDF5 failures itself, in one line; HDF5's own error stack
// printout (dozens of lines per failure) is switched off.
inline void quiet_errors() {
  static const bool done = [] { return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
  (void)done;
}

// A new file whose close also closes anything still open in it; all_ranks:
// every rank creates it together and writes its own rows (parallel/hdf5_ranks.hpp).
inline hid_t create_file(const std::string& path, bool all_ranks = false) {
  quiet_errors();
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create file access list");
  check(H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG), "set close degree");
  if (all_ranks) open_on_all_ranks(fapl.id());
  return H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id());
}

template <class T>
hid_t native_type();
template <>
inline hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
inline hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
inline hid_t native_type<std::uint64_t>() {
  return H5T_NATIVE_UINT64;
}
template <>
inline hid_t native_type<std::uint32_t>() {
  return H5T_NATIVE_UINT32;
}
template <>
inline hid_t native_type<int>() {
  return H5T_NATIVE_INT;
}

template <class T>
void write_attribute(hid_t obj, const std::string& name, const std::vector<T>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create attribute space");
  Handle attr(H5Acreate2(obj, name.c_str(), native_type<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "create attribute " + name);
  check(H5Awrite(attr.id(), native_type<T>(), values.data()), "write attribute " + name);
}
template <class T>
void write_attribute(hid_t obj, const std::string& name, T value) {
  write_attribute<T>(obj, name, std::vector<T>{value});
}
inline void write_string_attribute(hid_t obj, const std::string& name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(type.id(), text.size() + 1), "size string type");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create scalar space");
  Handle attr(H5Acreate2(obj, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "create attribute " + name);
  check(H5Awrite(attr.id(), type.id(), text.c_str()), "write attribute " + name);
}

template <class T>
std::vector<T> read_attribute(hid_t obj, const std::string& name) {
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  Handle space(H5Aget_space(attr.id()), H5Sclose, "get attribute space");
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  std::vector<T> v(static_cast<std::size_t>(n));
  check(H5Aread(attr.id(), native_type<T>(), v.data()), "read attribute " + name);
  return v;
}
inline std::string read_string_attribute(hid_t obj, const std::string& name) {
  Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  Handle type(H5Aget_type(attr.id()), H5Tclose, "get attribute type");
  std::string s(H5Tget_size(type.id()), '\0');
  check(H5Aread(attr.id(), type.id(), s.data()), "read attribute " + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

// This process's rows [first, first + rows) of a dataset of `total` rows: all
// of them, or one rank's share of a file every rank writes together (then
// `transfer` is a collective transfer list and every rank calls each write).
struct RowSlab {
  hsize_t first = 0, rows = 0, total = 0;
  hid_t transfer = H5P_DEFAULT;
  static RowSlab whole(hsize_t n) { return {0, n, n, H5P_DEFAULT}; }
};

// total x cols dataset (cols == 1 writes a 1-D dataset); data holds this process's rows.
template <class T>
void write_rows(hid_t group, const std::string& name, const std::vector<T>& data, const RowSlab& slab,
                hsize_t cols) {
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {slab.total, cols}, mine[2] = {slab.rows, cols}, start[2] = {slab.first, 0};
  Handle file_space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "create dataspace");
  Handle set(H5Dcreate2(group, name.c_str(), native_type<T>(), file_space.id(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  if (slab.total * cols == 0) return;
  Handle memory_space(H5Screate_simple(rank, mine, nullptr), H5Sclose, "create dataspace");
  if (slab.rows == 0) {  // a rank with no particle still takes part in a collective write
    check(H5Sselect_none(file_space.id()), "select rows");
    check(H5Sselect_none(memory_space.id()), "select rows");
  } else {
    check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, mine, nullptr), "select rows");
  }
  check(H5Dwrite(set.id(), native_type<T>(), memory_space.id(), file_space.id(), slab.transfer, data.data()),
        "write dataset " + name);
}
template <class T>
void write_dataset(hid_t group, const std::string& name, const std::vector<T>& data, hsize_t rows,
                   hsize_t cols) {
  write_rows<T>(group, name, data, RowSlab::whole(rows), cols);
}
template <class T>
std::vector<T> read_dataset(hid_t group, const std::string& name) {
  Handle set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
  Handle space(H5Dget_space(set.id()), H5Sclose, "get dataspace");
  std::vector<T> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id())));
  if (!v.empty())
    check(H5Dread(set.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
          "read dataset " + name);
  return v;
}
inline bool has_link(hid_t group, const std::string& name) {
  return H5Lexists(group, name.c_str(), H5P_DEFAULT) > 0;
}

}  // namespace ksph::h5
