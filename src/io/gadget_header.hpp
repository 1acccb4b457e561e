#pragma once
// The /Header attributes every GADGET/SWIFT-layout file ksph writes shares
// (snapshots and initial-condition files): the box, the particle counts of
// type 0 and the time. Callers add their own attributes beside them.
#include <hdf5.h>

#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "io/hdf5_file.hpp"
#include "io/particle_file.hpp"

namespace ksph {

template <int Dim>
void write_gadget_header(hid_t g, const Box<Dim>& box, std::size_t n, double time) {
  std::vector<double> size(3, 1.0), lower(3, 0.0);
  for (int d = 0; d < Dim; ++d) size[d] = box.extent[d], lower[d] = box.lo[d];
  std::vector<std::uint32_t> count(6, 0), high(6, 0);
  count[0] = static_cast<std::uint32_t>(n & 0xffffffffu);
  high[0] = static_cast<std::uint32_t>(static_cast<std::uint64_t>(n) >> 32);
  h5::write_attribute<double>(g, "Time", time);
  h5::write_attribute<double>(g, "BoxSize", size);
  h5::write_attribute<double>(g, "BoxLowerCorner", lower);
  h5::write_attribute<int>(g, "Dimension", Dim);
  h5::write_attribute<std::uint32_t>(g, "NumPart_ThisFile", count);
  h5::write_attribute<std::uint32_t>(g, "NumPart_Total", count);
  h5::write_attribute<std::uint32_t>(g, "NumPart_Total_HighWord", high);
  h5::write_attribute<double>(g, "MassTable", std::vector<double>(6, 0.0));
  h5::write_attribute<int>(g, "NumFilesPerSnapshot", 1);
  h5::write_attribute<int>(g, "Flag_Entropy_ICs", 0);  // InternalEnergy holds u (what SWIFT reads)
  h5::write_string_attribute(g, "BoxBoundary", join_boundary(box_boundary(box)));
  h5::write_string_attribute(g, "Code", "ksph");
}

}  // namespace ksph
