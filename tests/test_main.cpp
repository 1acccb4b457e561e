// GoogleTest main that brackets the run with Kokkos initialisation, so
// --kokkos-threads=N and --kokkos-num-threads=N work on every test binary
// (core/kokkos_args.hpp passes Kokkos the spelling it reads).
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <cstdlib>

#include "core/kokkos_args.hpp"

int main(int argc, char** argv) {
  // Kokkos prints OpenMP binding advice on stdout unless OMP_PROC_BIND is set,
  // which gtest_discover_tests would read as test names.
  setenv("OMP_PROC_BIND", "false", 0);
  ::testing::InitGoogleTest(&argc, argv);
  ksph::KokkosArgs args(argc, argv);
  Kokkos::ScopeGuard guard(args.argc(), args.argv());
  return RUN_ALL_TESTS();
}
