// The collectives of src/parallel/comm.hpp on MPI (MPI_COMM_WORLD).
#include <mpi.h>

#include <chrono>
#include <climits>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "parallel/comm.hpp"

namespace ksph {

namespace {
// Adds the time until the end of its scope to `total`: the time inside MPI calls.
struct InMpi {
  double& total;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  ~InMpi() { total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};
bool under_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}
bool mpi_running() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  return init && !fin;
}
int as_int(long v, const char* what) {
  if (v < 0 || v > INT_MAX)
    throw std::length_error(std::string("MPI: ") + what + " of " + std::to_string(v) +
                            " values exceeds one message (2^31 - 1)");
  return static_cast<int>(v);
}
std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> d(counts.size(), 0);
  long s = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    d[r] = as_int(s, "a message offset");
    s += counts[r];
  }
  return d;
}
std::vector<int> int_counts(const std::vector<long>& c) {
  std::vector<int> out(c.size());
  for (std::size_t r = 0; r < c.size(); ++r) out[r] = as_int(c[r], "a message");
  return out;
}
}  // namespace

Comm& Comm::world() {
  static Comm c;
  static bool asked = false;
  if (!asked && mpi_running()) {
    MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
    asked = true;
  }
  return c;
}

#define KSPH_ALLREDUCE(T, MT, OP)                     \
  if (size_ == 1) return v;                           \
  T out{};                                            \
  const InMpi t{seconds_in_mpi_};                     \
  MPI_Allreduce(&v, &out, 1, MT, OP, MPI_COMM_WORLD); \
  return out;

double Comm::sum(double v) const { KSPH_ALLREDUCE(double, MPI_DOUBLE, MPI_SUM) }
double Comm::min(double v) const { KSPH_ALLREDUCE(double, MPI_DOUBLE, MPI_MIN) }
double Comm::max(double v) const { KSPH_ALLREDUCE(double, MPI_DOUBLE, MPI_MAX) }
long Comm::sum(long v) const { KSPH_ALLREDUCE(long, MPI_LONG, MPI_SUM) }
#undef KSPH_ALLREDUCE

void Comm::sum(std::vector<long>& v) const {
  if (size_ == 1 || v.empty()) return;
  const InMpi t{seconds_in_mpi_};
  MPI_Allreduce(MPI_IN_PLACE, v.data(), as_int(static_cast<long>(v.size()), "a reduction"), MPI_LONG, MPI_SUM,
                MPI_COMM_WORLD);
}

void Comm::sum(std::vector<double>& v) const {
  if (size_ == 1 || v.empty()) return;
  const InMpi t{seconds_in_mpi_};
  MPI_Allreduce(MPI_IN_PLACE, v.data(), as_int(static_cast<long>(v.size()), "a reduction"), MPI_DOUBLE,
                MPI_SUM, MPI_COMM_WORLD);
}

void Comm::max(std::vector<double>& v) const {
  if (size_ == 1 || v.empty()) return;
  const InMpi t{seconds_in_mpi_};
  MPI_Allreduce(MPI_IN_PLACE, v.data(), as_int(static_cast<long>(v.size()), "a reduction"), MPI_DOUBLE,
                MPI_MAX, MPI_COMM_WORLD);
}

long Comm::sum_before(long v) const {
  if (size_ == 1) return 0;
  long out = 0;
  const InMpi t{seconds_in_mpi_};
  MPI_Exscan(&v, &out, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  return rank_ == 0 ? 0 : out;  // MPI leaves rank 0's result undefined
}

void Comm::exchange_counts(const std::vector<long>& to, std::vector<long>& from) const {
  from.assign(size_, 0);
  if (size_ == 1) {
    from = to;
    return;
  }
  const InMpi t{seconds_in_mpi_};
  MPI_Alltoall(to.data(), 1, MPI_LONG, from.data(), 1, MPI_LONG, MPI_COMM_WORLD);
}

void Comm::alltoallv(const double* send, const std::vector<long>& to, double* recv,
                     const std::vector<long>& from) const {
  const std::vector<int> sc = int_counts(to), rc = int_counts(from);
  const std::vector<int> sd = displacements(sc), rd = displacements(rc);
  const InMpi t{seconds_in_mpi_};
  MPI_Alltoallv(send, sc.data(), sd.data(), MPI_DOUBLE, recv, rc.data(), rd.data(), MPI_DOUBLE,
                MPI_COMM_WORLD);
}

void Comm::gather(const double* send, long count, std::vector<double>& recv,
                  std::vector<long>& counts) const {
  const int n = as_int(count, "a gather");
  const InMpi t{seconds_in_mpi_};
  std::vector<int> c(size_, 0);
  MPI_Gather(&n, 1, MPI_INT, c.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> d;
  if (root()) {
    d = displacements(c);
    long total = 0;
    for (int r : c) total += r;
    recv.resize(total);
    counts.assign(c.begin(), c.end());
  }
  MPI_Gatherv(send, n, MPI_DOUBLE, root() ? recv.data() : nullptr, c.data(), root() ? d.data() : nullptr,
              MPI_DOUBLE, 0, MPI_COMM_WORLD);
}

void Comm::broadcast(std::vector<double>& v) const {
  if (size_ == 1) return;
  const InMpi t{seconds_in_mpi_};
  long n = static_cast<long>(v.size());
  MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  v.resize(n);
  MPI_Bcast(v.data(), as_int(n, "a broadcast"), MPI_DOUBLE, 0, MPI_COMM_WORLD);
}

void Comm::abort(int status) const {
  if (mpi_running() && size_ > 1) MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

CommSession::CommSession(int& argc, char**& argv) {
  if (!under_launcher() || mpi_running()) return;
  MPI_Init(&argc, &argv);
  started_ = true;
  Comm::world();
}
CommSession::~CommSession() {
  if (started_ && mpi_running()) MPI_Finalize();
}
const char* comm_library() { return "MPI"; }

}  // namespace ksph
