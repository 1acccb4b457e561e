#pragma once
// How OpenMP threads wait between parallel regions. GNU OpenMP spins ~300000
// times before a waiting thread sleeps. Alone on the cores that is the
// fastest (a step launches many short regions, and a passive wait pays a
// wake-up for each: 53 % slower on the default scene at 64^2); beside another
// busy process it burns the core that process needs, and both slow down many
// times (4-10x; perf/run_wait_policy.sh, perf/README.md).
//
// So ksph looks before it starts: it samples the machine's CPU time for a
// moment (/proc/stat) and, when other processes keep busy cores ksph's threads
// would need, runs with a passive wait (OMP_WAIT_POLICY=passive). libgomp
// reads its settings when it is loaded, before main(), so the setting takes
// effect by running the program again with it, once. A user's own
// OMP_WAIT_POLICY or GOMP_SPINCOUNT always wins; a load that starts after
// ksph does is not seen.
#include <unistd.h>

#include <Kokkos_Core.hpp>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

namespace ksph {

// CPU-seconds (in clock ticks) of the whole machine: busy and total.
struct CpuTicks {
  double busy = 0, total = 0;
  bool ok = false;
};
inline CpuTicks read_cpu_ticks() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  CpuTicks t;
  if (!(in >> cpu) || cpu != "cpu") return t;
  double v[10] = {};
  for (double& x : v) in >> x;  // user nice system idle iowait irq softirq steal guest guest_nice
  const double idle = v[3] + v[4];
  t.total = v[0] + v[1] + v[2] + v[3] + v[4] + v[5] + v[6] + v[7];
  t.busy = t.total - idle;
  t.ok = static_cast<bool>(in);
  return t;
}

// The threads the run will use: the Kokkos flag, else OMP_NUM_THREADS, else every core.
inline int planned_threads(char** argv, int cores) {
  for (char** a = argv + 1; *a; ++a)
    for (const char* flag : {"--kokkos-threads=", "--kokkos-num-threads="})
      if (std::strncmp(*a, flag, std::strlen(flag)) == 0) return std::atoi(*a + std::strlen(flag));
  if (const char* s = std::getenv("OMP_NUM_THREADS")) return std::atoi(s);
  return cores;
}

// Cores other processes keep busy, averaged over `window` (the caller sleeps meanwhile).
inline double busy_cores(std::chrono::milliseconds window, int cores) {
  const CpuTicks a = read_cpu_ticks();
  std::this_thread::sleep_for(window);
  const CpuTicks b = read_cpu_ticks();
  if (!a.ok || !b.ok || b.total <= a.total) return 0.0;
  return cores * (b.busy - a.busy) / (b.total - a.total);
}

// Re-executes the program with a passive wait when the machine is busy;
// returns when it did not (quiet machine, the user chose, not an OpenMP
// build, or exec failed: the run goes on as it is).
inline void apply_wait_policy(char** argv) {
#if defined(KOKKOS_ENABLE_OPENMP)
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT") || std::getenv("KSPH_WAIT_POLICY_SET"))
    return;
  setenv("KSPH_WAIT_POLICY_SET", "1", 1);  // looked once; never twice, whatever exec does
  const int cores = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  const int threads = planned_threads(argv, cores);
  if (cores < 1 || threads < 2) return;  // one thread never waits for another
  const double others = busy_cores(std::chrono::milliseconds(40), cores);
  if (cores - others >= threads - 0.5) return;  // enough idle cores: spinning costs no one
  setenv("OMP_WAIT_POLICY", "passive", 1);
  execv("/proc/self/exe", argv);
  unsetenv("OMP_WAIT_POLICY");  // exec failed: run as the user started it
#else
  (void)argv;
#endif
}

}  // namespace ksph
