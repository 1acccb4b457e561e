#pragma once
// diagnostics.csv: one row per diagnostics interval, flushed and checked per
// row (a full disk stops the run with OutputError, not a silently short file).
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <string>

#include "io/output_file.hpp"
#include "sim/diagnostics.hpp"

namespace ksph {

class DiagnosticsCsv {
 public:
  DiagnosticsCsv(const std::string& path, bool append)
      : path_(path), out_(path, append ? std::ios::app : std::ios::trunc) {
    if (!out_) throw OutputError("cannot write " + path + errno_text(errno));
    if (!append)
      out_ << "step,time,dt,kinetic,thermal,total,momentum_x,momentum_y,momentum_z,mass,h_min,h_max,"
              "neighbors_min,neighbors_max,h_unconverged\n";
  }
  void write(long step, const Diagnostics& d) {
    char line[512];
    std::snprintf(line, sizeof line,
                  "%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.9g,%.9g,%g,%g,%d\n", step,
                  d.time, d.dt, d.kinetic, d.thermal, d.total(), d.momentum[0], d.momentum[1], d.momentum[2],
                  d.mass, d.h_min, d.h_max, d.nnb_min, d.nnb_max, d.h_unconverged);
    errno = 0;
    injected_fault("diagnostics", path_);
    out_ << line;
    out_.flush();
    if (!out_) throw OutputError("cannot write " + path_ + errno_text(errno));
  }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace ksph
