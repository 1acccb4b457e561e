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
// any iterate of h, outgrew its domain cell's halo or a halo it reaches into
// (then the caller widens them and evaluates again).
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

// Per domain cell: the halo width its particles need, from each cell's largest
// support (over every rank): the largest support in the cell or reaching into
// it (DomainMap::supports_reaching) times `slack`, plus the one cell a
// neighbour window may reach past the support.
template <int Dim, class Space>
std::vector<double> halo_widths(const Distribution<Dim, Space>& dist, const std::vector<double>& support,
                                double slack, double cell_width) {
  std::vector<double> w = dist.map().supports_reaching(support);
  for (double& v : w) v = slack * v + cell_width;
  return w;
}

// A support: `radius` times the larger of h and the largest h the last density solve searched with.
template <class Space>
struct SweptSupport {
  ScalarView<Space> h, swept;
  double radius;
  KOKKOS_INLINE_FUNCTION double operator()(int i) const {
    return radius * math::max(static_cast<double>(h(i)), static_cast<double>(swept(i)));
  }
};

template <int Dim, class Space>
struct GhostSync {
  Distribution<Dim, Space>* dist;
  double support;                     // kernel radius in units of h
  const std::vector<double>* before;  // per domain cell: the largest support when the ghosts were gathered
  const std::vector<double>* halo;    // and the width they were gathered for
  double cell_width;                  // the cell grid's width (a neighbour window spans up to one more)
  std::vector<double>* needed;        // out: per domain cell, the width the density pass's h needs
  bool over_all;                      // the half shell over every particle: decided from every rank's counts

  static constexpr bool distributed = true;
  // solved: the particles whose h the pass solved (the others kept theirs);
  // swept: each one's largest h searched (every iterate's search, not only the
  // final h's: the ghosts of a window must be whole)
  bool density_done(const ParticleSet<Dim, Space>& ps, const ActiveSet<Space>& solved,
                    const ScalarView<Space>& swept) const {
    std::vector<double> most = dist->largest_support(
        ps, solved, SweptSupport<Space>{ps.scalar(Scalar::SmoothingLength), swept, support});
    for (std::size_t c = 0; c < most.size(); ++c) most[c] = std::max(most[c], (*before)[c]);
    *needed = halo_widths(*dist, most, 1.0, cell_width);
    for (std::size_t c = 0; c < needed->size(); ++c)
      if ((*needed)[c] > (*halo)[c]) return false;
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
