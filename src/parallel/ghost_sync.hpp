#pragma once
// The ghost refreshes of a force evaluation on several ranks (the Ghosts of
// sim/force_recipe.hpp): after each phase whose results a later phase reads
// from neighbours, the ghosts take their owners' new values. Per-particle
// steps that need no neighbour (EOS, force factors) run on the ghosts too,
// from the same inputs, so they need no message.
//   density       rho, h, Omega, div v, curl v, neighbour count
//   IAD           C and its validity weight (2D/3D IAD runs)
//   switch        alpha and d alpha / dt (time-dependent viscosity switches)
// (The SPHENIX switch's alpha_D changes after the force pass only: the ghosts
// of the next evaluation carry it.)
// After the density pass it also checks that no owned particle's support, at
// any iterate of h, outgrew the halo (then the caller widens it and evaluates again).
#include <type_traits>
#include <utility>
#include <vector>

#include "parallel/distribution.hpp"
#include "physics/density.hpp"
#include "physics/iad.hpp"

namespace ksph {

// What a ghost carries when it arrives: what is read from it before a
// refresh above brings the rest (Records leave the other attributes NaN, so a
// pass that read one would show at once). Beside id, position, velocity, mass:
//   h, time bin     a due ghost wakes this rank's particles within its support
//   u or A          the EOS on the ghosts, the conductivity
//   alpha_D         the conductivity switch's (changes after the force pass only)
// Left out: acceleration, rates, the last step, signal speed (only a particle's
// own kick and step read them), P and c (the EOS makes them), and the fields
// of the density and switch refreshes. 3D Sedov: 12 doubles a ghost, not 27.
inline FieldSet ghost_record_fields() {
  FieldSet f;
  for (Scalar s : {Scalar::SmoothingLength, Scalar::TimeBin, Scalar::InternalEnergy, Scalar::Entropy,
                   Scalar::DiffusionAlpha})
    f.add(s);
  return f;
}

template <int Dim, class Space>
struct GhostSync {
  Distribution<Dim, Space>* dist;
  double support;     // kernel radius in units of h
  double halo_width;  // the width the ghosts were gathered for
  double cell_width;  // the cell grid's width (a neighbour window spans up to one more)
  double* needed;     // out: the width the density pass's h needs
  bool over_all;      // the half shell over every particle: decided from every rank's counts

  static constexpr bool distributed = true;
  bool density_done(const ParticleSet<Dim, Space>& ps, const DensityReport& report) const {
    const double hmax = DensitySolver<Dim, Space>::largest_h(ps, dist->owned());
    // every iterate's search, not only the final h's (the ghosts of a window must be whole)
    *needed = support * dist->comm().max(std::max(hmax, report.h_swept)) + cell_width;
    if (*needed > halo_width) return false;
    refresh_if(ps, {Scalar::Density, Scalar::SmoothingLength, Scalar::Omega, Scalar::DivV, Scalar::CurlV,
                    Scalar::NeighborCount});
    return true;
  }
  void iad_done(const ParticleSet<Dim, Space>&, const IadMatrices<Dim, Space>& m) const { refresh_iad(m); }
  void switch_done(const ParticleSet<Dim, Space>& ps) const {
    refresh_if(ps, {Scalar::ViscosityAlpha, Scalar::AlphaRate});
  }
  bool half_shell_over_all(int, int) const { return over_all; }
  const IndexView<Space>& owned_before() const { return dist->owned_before(); }
  static double global_max(double v) { return Comm::world().max(v); }

 private:
  // One message per phase: every field the phase made, side by side.
  void refresh_if(const ParticleSet<Dim, Space>& ps, std::initializer_list<Scalar> fields) const {
    std::vector<std::decay_t<decltype(ps.scalar(Scalar::Density))>> views;
    for (Scalar f : fields)
      if (ps.has(f)) views.push_back(ps.scalar(f));
    dist->refresh(views);
  }
  // C's Dim x Dim columns (LayoutLeft: each contiguous) and ok, in one message
  void refresh_iad(const IadMatrices<Dim, Space>& m) const {
    std::vector<Real*> columns;
    for (int k = 0; k < Dim * Dim; ++k) columns.push_back(m.C.data() + k * m.C.stride(1));
    columns.push_back(m.ok.data());
    dist->refresh(columns);
  }
};

}  // namespace ksph
