#pragma once
// How OpenMP threads wait between parallel regions. GNU OpenMP spins for
// ~300000 iterations before it sleeps (OMP_WAIT_POLICY unset); alone on the
// cores that saves a wake-up per region, beside another busy process it burns
// the cores that process needs and both slow down many times (the default
// scene at 64^2: 63 s beside a compiler, 7.9 s with a passive wait).
//
// libgomp reads its settings when it is loaded, before main(), so a setting
// chosen here takes effect by running the program again with it: ksph sets
// GOMP_SPINCOUNT (see kSpinCount) and re-executes itself, once, unless the
// user set OMP_WAIT_POLICY or GOMP_SPINCOUNT (their setting wins) or the
// backend is not OpenMP. perf/run_wait_policy.sh measures the choice.
#include <unistd.h>

#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <string>

namespace ksph {

// Spins before a waiting thread sleeps: short enough that a busy neighbour
// gets the core back within tens of microseconds, long enough that the next
// region of a step finds the threads still awake.
inline constexpr const char* kSpinCount = "10000";

// Re-executes the program with the wait setting; returns only when it did not
// (already set, not an OpenMP build, or exec failed: the run goes on as it is).
inline void apply_wait_policy(char** argv) {
#if defined(KOKKOS_ENABLE_OPENMP)
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT") || std::getenv("KSPH_WAIT_POLICY_SET"))
    return;
  setenv("GOMP_SPINCOUNT", kSpinCount, 1);
  setenv("KSPH_WAIT_POLICY_SET", "1", 1);  // never twice, whatever exec does
  execv("/proc/self/exe", argv);
  unsetenv("GOMP_SPINCOUNT");  // exec failed: run as the user started it
#else
  (void)argv;
#endif
}

}  // namespace ksph
