// GoogleTest main that brackets the run with Kokkos initialisation, so
// --kokkos-threads=N (3.4) / --kokkos-num-threads=N (4.x) work on every test binary.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  Kokkos::ScopeGuard guard(argc, argv);
  return RUN_ALL_TESTS();
}
