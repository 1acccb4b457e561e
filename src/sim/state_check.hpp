#pragma once
// The state health check run after every step: the first particle (in memory
// order, so the answer does not depend on the thread count) whose position,
// velocity or acceleration is not finite, or whose density, smoothing length,
// thermal variable or pressure is not finite or has the wrong sign. One
// reduction over the particles; the culprit's fields are then read on the host.
#include <climits>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>

#include "core/particle_set.hpp"

namespace ksph {

struct StateFault {
  bool found = false;
  long index = -1;  // memory order at the time of the check
  ParticleId id = 0;
  std::string field;  // the first field that is wrong, as the snapshot names it
  double value = 0.0;
  std::string expected;  // "finite", "finite and > 0", "finite and >= 0"
  int dim = 0;
  double x[3] = {0, 0, 0};

  // "particle id 17 at (0.5, 0.25): Density is -nan (expected finite and > 0)"
  std::string describe() const {
    std::ostringstream s;
    s.precision(6);
    s << "particle id " << id << " at (";
    for (int d = 0; d < dim; ++d) s << (d ? ", " : "") << x[d];
    s << "): " << field << " is " << value << " (expected " << expected << ")";
    return s.str();
  }
};

template <int Dim, class Space>
StateFault check_state(const ParticleSet<Dim, Space>& ps) {
  // What each checked scalar must be: > 0 (positive) or >= 0.
  struct Rule {
    Scalar field;
    const char* name;
    bool positive;
  };
  static constexpr Rule rules[] = {{Scalar::Density, "Density", true},
                                   {Scalar::SmoothingLength, "SmoothingLength", true},
                                   {Scalar::InternalEnergy, "InternalEnergy", false},
                                   {Scalar::Entropy, "Entropy", false},
                                   {Scalar::Pressure, "Pressure", false}};
  constexpr int kRules = sizeof(rules) / sizeof(rules[0]);
  ScalarView<Space> s[kRules];
  bool positive[kRules];
  for (int r = 0; r < kRules; ++r) {
    if (ps.has(rules[r].field)) s[r] = ps.scalar(rules[r].field);
    positive[r] = rules[r].positive;
  }
  const auto s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3], s4 = s[4];  // device lambdas copy views, not arrays
  const bool p0 = positive[0], p1 = positive[1], p2 = positive[2], p3 = positive[3], p4 = positive[4];
  const auto x = ps.position();
  const auto v = ps.velocity();
  const auto a = ps.has(Vector::Acceleration) ? ps.vector(Vector::Acceleration) : VectorView<Dim, Space>();
  int first = INT_MAX;
  Kokkos::parallel_reduce(
      "ksph::state_check", Kokkos::RangePolicy<Space>(0, ps.size()),
      KOKKOS_LAMBDA(int i, int& m) {
        auto good = [](const ScalarView<Space>& f, int k, bool pos) {
          if (f.extent(0) == 0) return true;
          const auto q = f(k);
          return math::is_finite(q) && (pos ? q > 0 : q >= 0);
        };
        bool ok = good(s0, i, p0) && good(s1, i, p1) && good(s2, i, p2) && good(s3, i, p3) && good(s4, i, p4);
        for (int d = 0; d < Dim; ++d) {
          ok = ok && math::is_finite(x(i, d)) && math::is_finite(v(i, d));
          if (a.extent(0)) ok = ok && math::is_finite(a(i, d));
        }
        if (!ok) m = math::min(m, i);
      },
      Kokkos::Min<int>(first));
  StateFault f;
  if (first == INT_MAX) return f;
  f.found = true;
  f.index = first;
  f.dim = Dim;
  const auto one = std::make_pair(static_cast<std::size_t>(first), static_cast<std::size_t>(first) + 1);
  auto host = [&](const auto& view) {
    if constexpr (std::decay_t<decltype(view)>::rank == 1)
      return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(view, one));
    else
      return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                 Kokkos::subview(view, one, Kokkos::ALL));
  };
  f.id = host(ps.ids())(0);
  // Two declarations: in the float build x is double and v float.
  const auto hx = host(x);
  const auto hv = host(v);
  for (int d = 0; d < Dim; ++d) f.x[d] = hx(0, d);
  auto report = [&](const std::string& name, double value, const char* expected) {
    if (f.field.empty()) f.field = name, f.value = value, f.expected = expected;
  };
  for (int d = 0; d < Dim; ++d)
    if (!math::is_finite(hx(0, d))) report("Coordinates", hx(0, d), "finite");
  for (int d = 0; d < Dim; ++d)
    if (!math::is_finite(hv(0, d))) report("Velocities", hv(0, d), "finite");
  if (a.extent(0)) {
    const auto ha = host(a);
    for (int d = 0; d < Dim; ++d)
      if (!math::is_finite(ha(0, d))) report("Accelerations", ha(0, d), "finite");
  }
  for (int r = 0; r < kRules; ++r) {
    if (!ps.has(rules[r].field)) continue;
    const double q = host(s[r])(0);
    if (!(math::is_finite(q) && (rules[r].positive ? q > 0 : q >= 0)))
      report(rules[r].name, q, rules[r].positive ? "finite and > 0" : "finite and >= 0");
  }
  return f;
}

// Test seam: KSPH_INJECT_NAN=<step> makes the density of the particle in slot 0
// NaN after that step, so that tests can fail a run whose last good state is sound.
inline long injected_nan_step() {
  const char* s = std::getenv("KSPH_INJECT_NAN");
  return s ? std::atol(s) : -1;
}
template <int Dim, class Space>
void inject_nan(const ParticleSet<Dim, Space>& ps) {
  Kokkos::deep_copy(Kokkos::subview(ps.scalar(Scalar::Density), 0), std::numeric_limits<double>::quiet_NaN());
}

}  // namespace ksph
