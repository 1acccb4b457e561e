#pragma once
// The ranks of a run and the few collectives ksph needs, on host buffers.
// Implemented twice: src/parallel/comm_mpi.cpp (KSPH_ENABLE_MPI) and
// src/parallel/comm_serial.cpp (one rank), so nothing outside those two files
// names MPI and a build without MPI differs in one object file only.
#include <vector>

namespace ksph {

class Comm {
 public:
  // Every rank of the run (one rank unless ksph runs under mpirun).
  static Comm& world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }

  double sum(double v) const;
  double min(double v) const;
  double max(double v) const;
  long sum(long v) const;
  bool any(bool v) const { return sum(static_cast<long>(v)) > 0; }
  void sum(std::vector<long>& v) const;  // element-wise, in place
  void sum(std::vector<double>& v) const;
  void max(std::vector<double>& v) const;  // element-wise, in place
  // The sum of v over the ranks before this one (0 on rank 0): where a rank's rows start.
  long sum_before(long v) const;

  // counts_to[r] values for rank r -> counts_from[r] values from rank r.
  void exchange_counts(const std::vector<long>& counts_to, std::vector<long>& counts_from) const;
  // send holds counts_to[r] values for each rank r in rank order; recv gets
  // counts_from[r] from each rank r in rank order (counts_from as exchange_counts gives).
  void alltoallv(const double* send, const std::vector<long>& counts_to, double* recv,
                 const std::vector<long>& counts_from) const;
  // Rank 0 receives every rank's values in rank order (others: recv untouched).
  void gather(const double* send, long count, std::vector<double>& recv, std::vector<long>& counts) const;
  // Rank 0's values on every rank.
  void broadcast(std::vector<double>& v) const;
  // Stops every rank with this exit status (no rank left waiting in a collective).
  [[noreturn]] void abort(int status) const;

  // Seconds this rank spent inside the collectives so far: moving data and
  // waiting for the other ranks (0 on one rank).
  double seconds_in_mpi() const { return seconds_in_mpi_; }

  // (the implementations set these)
  int rank_ = 0, size_ = 1;
  mutable double seconds_in_mpi_ = 0.0;
};

// Starts MPI when ksph runs under a launcher (mpirun sets its environment) and
// finalises it at exit; without one, nothing starts and the run has one rank.
class CommSession {
 public:
  CommSession(int& argc, char**& argv);
  ~CommSession();
  CommSession(const CommSession&) = delete;
  CommSession& operator=(const CommSession&) = delete;

 private:
  bool started_ = false;
};

// "MPI" when this build can run on several ranks, else "none".
const char* comm_library();

}  // namespace ksph
