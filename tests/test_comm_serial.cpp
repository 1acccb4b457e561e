// The one-rank collectives (src/parallel/comm_serial.cpp and hdf5_ranks_none.cpp, what a build with
// KSPH_ENABLE_MPI=OFF links): compiled here beside the MPI build so CI checks
// that the build without MPI still compiles them, and that they do what one
// rank of MPI would.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "parallel/comm.hpp"
#include "parallel/hdf5_ranks.hpp"

#define CHECK(c)                                                           \
  do {                                                                     \
    if (!(c)) {                                                            \
      std::fprintf(stderr, "%s:%d: failed: %s\n", __FILE__, __LINE__, #c); \
      std::exit(1);                                                        \
    }                                                                      \
  } while (0)

int main(int argc, char** argv) {
  ksph::CommSession session(argc, argv);
  const ksph::Comm& c = ksph::Comm::world();
  CHECK(c.rank() == 0 && c.size() == 1 && c.root() && !c.distributed());
  CHECK(c.sum(2.5) == 2.5 && c.min(-1.0) == -1.0 && c.max(3.0) == 3.0 && c.sum(7L) == 7L);
  CHECK(c.any(true) && !c.any(false));
  CHECK(c.sum_before(5L) == 0);
  std::vector<double> m{1.5, -2.0};
  c.max(m);
  CHECK(m.size() == 2 && m[0] == 1.5 && m[1] == -2.0);
  std::vector<long> to{3}, from;
  c.exchange_counts(to, from);
  CHECK(from.size() == 1 && from[0] == 3);
  const double send[3] = {1, 2, 3};
  double recv[3] = {0, 0, 0};
  c.alltoallv(send, to, recv, from);
  CHECK(recv[0] == 1 && recv[1] == 2 && recv[2] == 3);
  std::vector<double> all;
  std::vector<long> counts;
  c.gather(send, 3, all, counts);
  CHECK(all.size() == 3 && all[2] == 3 && counts.size() == 1 && counts[0] == 3);
  CHECK(c.seconds_in_mpi() == 0.0);
  CHECK(std::string(ksph::comm_library()) == "none");
  CHECK(!ksph::h5::ranks_write_together());  // one process writes each snapshot
  std::printf("one-rank collectives: ok\n");
  return 0;
}
