#pragma once
// Parallel HDF5: every rank writes its own rows of one snapshot file at once
// (MPI-IO, collective transfers), so no rank holds the whole set at output.
// Implemented twice, like parallel/comm.hpp: hdf5_ranks_mpi.cpp where this
// build has MPI and an HDF5 built for it (Debian: libhdf5-openmpi-dev), and
// hdf5_ranks_none.cpp otherwise (rank 0 then writes every rank's particles,
// gathered).
#include <hdf5.h>

namespace ksph::h5 {

// Whether this build can write one file from every rank at once.
bool ranks_write_together();
// File access: the file is opened by every rank of the run together.
void open_on_all_ranks(hid_t file_access);
// Transfer: each rank's rows travel in one collective write.
void write_collectively(hid_t transfer);

}  // namespace ksph::h5
