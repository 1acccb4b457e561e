#pragma once
// Updates the viscosity alpha of the active particles after their density
// pass, with the scene's switch (physics/switches/registry.hpp).
#include "neighbors/pair_contract.hpp"
#include "physics/options.hpp"

namespace ksph {

// (public for nvcc: the device lambda must not sit inside a generic lambda)
template <class S, int Dim, class Space, class Elapsed>
void apply_switch(const ParticleSet<Dim, Space>& ps, const PhysicsOptions& opt, double support,
                  const ActiveSet<Space>& active, const Elapsed& elapsed,
                  const ScalarView<Space>& divv_before) {
  const auto f = FluidViews<Dim, Space>::from(ps);
  const SwitchState base{static_cast<Real>(opt.alpha_min),
                         static_cast<Real>(opt.alpha_max),
                         static_cast<Real>(opt.switch_decay),
                         static_cast<Real>(support),
                         Real(0),
                         Real(0)};
  Kokkos::parallel_for(
      "ksph::viscosity_switch", Kokkos::RangePolicy<Space>(0, active.count), KOKKOS_LAMBDA(int k) {
        const int i = active(k);
        SwitchState s = base;
        s.dt = static_cast<Real>(elapsed(i));
        if (S::needs_history) s.divv_before = divv_before(i);  // (no capture inside if constexpr: nvcc)
        S::update(f, i, s);
      });
}

// elapsed(i): the time since particle i's last force evaluation (0 at the first);
// divv_before(i): its div v then (filled by keep_divv_history when the switch needs it).
template <int Dim, class Space, class Elapsed>
void update_viscosity_switch(const ParticleSet<Dim, Space>& ps, const PhysicsOptions& opt, double support,
                             const ActiveSet<Space>& active, const Elapsed& elapsed,
                             const ScalarView<Space>& divv_before) {
  if (!opt.has_alpha_field()) return;
  with_switch(opt.viscosity_switch,
              [&](auto sw) { apply_switch<decltype(sw)>(ps, opt, support, active, elapsed, divv_before); });
}

inline bool switch_needs_history(const PhysicsOptions& opt) {
  return opt.has_alpha_field() &&
         with_switch(opt.viscosity_switch, [](auto sw) { return decltype(sw)::needs_history; });
}

// Keeps the active particles' div v before their density pass overwrites it.
template <int Dim, class Space>
void keep_divv_history(const ParticleSet<Dim, Space>& ps, const ActiveSet<Space>& active,
                       ScalarView<Space>& divv_before) {
  if (divv_before.extent(0) < ps.size())
    divv_before = ScalarView<Space>("ksph::switch::divv_before", ps.size());
  const auto divv = ps.scalar(Scalar::DivV);
  const auto out = divv_before;
  Kokkos::parallel_for(
      "ksph::switch::history", Kokkos::RangePolicy<Space>(0, active.count), KOKKOS_LAMBDA(int k) {
        const int i = active(k);
        out(i) = divv(i);
      });
}

// Puts the kept div v back (an evaluation stopped after its density pass).
template <int Dim, class Space>
void restore_divv_history(const ParticleSet<Dim, Space>& ps, const ActiveSet<Space>& active,
                          const ScalarView<Space>& divv_before) {
  const auto divv = ps.scalar(Scalar::DivV);
  Kokkos::parallel_for(
      "ksph::switch::restore_history", Kokkos::RangePolicy<Space>(0, active.count), KOKKOS_LAMBDA(int k) {
        const int i = active(k);
        divv(i) = divv_before(i);
      });
}

}  // namespace ksph
