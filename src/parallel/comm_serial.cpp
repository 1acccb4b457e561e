// One rank, no MPI: the collectives of src/parallel/comm.hpp on a single process.
#include <algorithm>
#include <cstdlib>

#include "parallel/comm.hpp"

namespace ksph {

Comm& Comm::world() {
  static Comm c;
  return c;
}
double Comm::sum(double v) const { return v; }
double Comm::min(double v) const { return v; }
double Comm::max(double v) const { return v; }
long Comm::sum(long v) const { return v; }
void Comm::sum(std::vector<long>&) const {}
void Comm::sum(std::vector<double>&) const {}
void Comm::max(std::vector<double>&) const {}
long Comm::sum_before(long) const { return 0; }
void Comm::exchange_counts(const std::vector<long>& to, std::vector<long>& from) const { from = to; }
void Comm::alltoallv(const double* send, const std::vector<long>& to, double* recv,
                     const std::vector<long>&) const {
  std::copy(send, send + to[0], recv);
}
void Comm::gather(const double* send, long count, std::vector<double>& recv,
                  std::vector<long>& counts) const {
  recv.assign(send, send + count);
  counts.assign(1, count);
}
void Comm::broadcast(std::vector<double>&) const {}
void Comm::abort(int status) const { std::exit(status); }

CommSession::CommSession(int&, char**&) {}
CommSession::~CommSession() = default;
const char* comm_library() { return "none"; }

}  // namespace ksph
