#pragma once
// snapshots.xmf: an XDMF temporal collection over every snapshot (Polyvertex
// topology, each dataset an attribute), so ParaView opens the whole series in one step.
// Committed like every output file (io/output_file.hpp): it is always the
// previous complete list or the new one, and lists only complete snapshots.
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "io/output_file.hpp"
#include "io/snapshot.hpp"

namespace ksph {

struct XdmfEntry {
  std::string file;  // relative to the .xmf
  double time;
  std::size_t particles;
};

inline void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries,
                       const std::vector<SnapshotField>& fields) {
  std::ostringstream out;
  {
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf "
           "Version=\"2.0\">\n<Domain>\n"
        << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& e : entries) {
      char t[64];
      std::snprintf(t, sizeof t, "%.17g", e.time);
      out << "  <Grid Name=\"" << e.file << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << t << "\"/>\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.particles << "\"/>\n"
          << "    <Geometry GeometryType=\"XYZ\">\n"
          << "      <DataItem Dimensions=\"" << e.particles << " 3\" NumberType=\"Float\" Precision=\"8\" "
          << "Format=\"HDF\">" << e.file << ":/PartType0/Coordinates</DataItem>\n    </Geometry>\n";
      for (const auto& f : fields) {
        if (f.name == "Coordinates") continue;
        const bool id = f.name == "ParticleIDs";
        out << "    <Attribute Name=\"" << f.name << "\" AttributeType=\"" << (f.vector ? "Vector" : "Scalar")
            << "\" Center=\"Node\">\n      <DataItem Dimensions=\"" << e.particles << (f.vector ? " 3" : "")
            << "\" NumberType=\"" << (id ? "UInt" : "Float") << "\" Precision=\"8\" Format=\"HDF\">" << e.file
            << ":/PartType0/" << f.name << "</DataItem>\n    </Attribute>\n";
      }
      out << "  </Grid>\n";
    }
    out << "</Grid>\n</Domain>\n</Xdmf>\n";
  }
  write_file_atomically(path, out.str(), "xdmf");
}

}  // namespace ksph
