// GoogleTest main that brackets the run with Kokkos initialisation, so
// --kokkos-threads=N (3.4) / --kokkos-num-threads=N (4.x) work on every test binary.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <cstdlib>

int main(int argc, char** argv) {
  // Kokkos prints OpenMP binding advice on stdout unless OMP_PROC_BIND is set,
  // which gtest_discover_tests would read as test names.
  setenv("OMP_PROC_BIND", "false", 0);
  ::testing::InitGoogleTest(&argc, argv);
  Kokkos::ScopeGuard guard(argc, argv);
  return RUN_ALL_TESTS();
}
