#pragma once
// The GPU shape TeamWindows (neighbors/loop_shape.hpp): a team per block of
// particles, a thread per particle, the vector lanes over each window's slots.
#include <string>

#include "neighbors/loop_shape.hpp"
#include "neighbors/windows.hpp"

namespace ksph {
namespace detail {

template <class Space>
struct TeamShape {
  static constexpr int vector = is_host_space<Space> ? 1 : 16;  // lanes per particle
  static constexpr int team = is_host_space<Space> ? 1 : 8;     // particles per team
};

template <int Dim, class Space, class Eval>
void run_team(const std::string& name, const LoopData<Dim, Space, Eval>& L, const Eval& ev,
              const ActiveSet<Space>& active) {
  using Policy = Kokkos::TeamPolicy<Space>;
  using Member = typename Policy::member_type;
  using Sums = SumsOf<Eval>;
  using C = Counts<Eval>;
  constexpr int T = TeamShape<Space>::team, V = TeamShape<Space>::vector;
  const int league = (active.count + T - 1) / T;
  Kokkos::parallel_for(
      name, Policy(league, T, V), KOKKOS_LAMBDA(const Member& team) {
        Kokkos::parallel_for(Kokkos::TeamThreadRange(team, T), [&](int t) {
          const int k = team.league_rank() * T + t;
          if (k >= active.count) return;
          const int i = active(k);
          const auto iv = ev.load_i(i);
          double xi[Dim];
          for (int d = 0; d < Dim; ++d) xi[d] = L.x(i, d);
          const double R = ev.radius(i, iv);
          const Real R2 = static_cast<Real>(R * R);
          Sums acc;
          acc.init();
          for_each_window(L.g, L.offsets, xi, R, [&](const Window<Dim>& w) {
            Sums part;
            Kokkos::parallel_reduce(
                Kokkos::ThreadVectorRange(team, w.begin, w.end),
                [&](int j, Sums& a) {
                  Real dx[Dim];
                  Real r2 = 0;
                  for (int d = 0; d < Dim; ++d) {
                    dx[d] = static_cast<Real>(w.shift[d] + w.sign[d] * L.xp[d][j]);
                    r2 += dx[d] * dx[d];
                  }
                  if (!(r2 < R2)) return;
                  Real jv[C::NJ1];
                  for (int q = 0; q < C::NJ; ++q) jv[q] = L.jp[q][j];
                  Real cs[C::NS > 0 ? C::NS : 1], cm[C::NM1];
                  ev.pair(iv, jv, dx, r2, w.mirror, cs, cm);
                  for (int q = 0; q < C::NS; ++q) a.sum[q] += cs[q];
                  for (int q = 0; q < C::NM; ++q) a.max[q] = a.max[q] < cm[q] ? cm[q] : a.max[q];
                },
                PairSumsReducer<Sums>(part));
            acc.join(part);
          });
          Kokkos::single(Kokkos::PerThread(team), [&]() { ev.finish(i, iv, acc); });
        });
      });
}

}  // namespace detail
}  // namespace ksph
