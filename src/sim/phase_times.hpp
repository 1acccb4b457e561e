#pragma once
// Wall time per phase of the step, each phase also a Kokkos profiling region
// (so Kokkos tools attribute kernels to it). A phase ends with a fence: on a
// GPU the time is the phase's own, not the launch's. On several ranks each
// phase also counts its time inside MPI calls (parallel/comm.hpp): the rest
// is the rank's own work in that phase.
#include <Kokkos_Core.hpp>
#include <array>
#include <chrono>
#include <string>

#include "parallel/comm.hpp"

namespace ksph {

enum class Phase : int { Bin, Density, Iad, Force, Integrate, Output, Exchange, Count };

inline constexpr std::array<const char*, static_cast<int>(Phase::Count)> kPhaseNames = {
    "bin_reorder", "density_h", "iad", "force", "integrate", "output", "exchange"};

class PhaseTimes {
 public:
  class Scope {
   public:
    Scope(PhaseTimes& t, Phase p)
        : t_(t), p_(p), start_(std::chrono::steady_clock::now()), mpi_start_(Comm::world().seconds_in_mpi()) {
      Kokkos::Profiling::pushRegion(std::string("ksph::") + kPhaseNames[static_cast<int>(p)]);
    }
    ~Scope() {
      Kokkos::fence();
      Kokkos::Profiling::popRegion();
      t_.seconds_[static_cast<int>(p_)] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      t_.mpi_seconds_[static_cast<int>(p_)] += Comm::world().seconds_in_mpi() - mpi_start_;
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimes& t_;
    Phase p_;
    std::chrono::steady_clock::time_point start_;
    double mpi_start_;
  };

  Scope time(Phase p) { return Scope(*this, p); }
  double seconds(Phase p) const { return seconds_[static_cast<int>(p)]; }
  // Of seconds(p), the time inside MPI calls (0 on one rank).
  double mpi_seconds(Phase p) const { return mpi_seconds_[static_cast<int>(p)]; }
  double total() const {
    double s = 0.0;
    for (double x : seconds_) s += x;
    return s;
  }
  void reset() {
    seconds_.fill(0.0);
    mpi_seconds_.fill(0.0);
  }

 private:
  std::array<double, static_cast<int>(Phase::Count)> seconds_{}, mpi_seconds_{};
};

}  // namespace ksph
