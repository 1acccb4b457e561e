// parallel/hdf5_ranks.hpp on MPI-IO (an HDF5 built with --enable-parallel).
#include <mpi.h>

#include <stdexcept>

#include "parallel/hdf5_ranks.hpp"

namespace ksph::h5 {

bool ranks_write_together() { return true; }

void open_on_all_ranks(hid_t file_access) {
  if (H5Pset_fapl_mpio(file_access, MPI_COMM_WORLD, MPI_INFO_NULL) < 0)
    throw std::runtime_error("HDF5: cannot open a file on every rank (MPI-IO)");
}

void write_collectively(hid_t transfer) {
  if (H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE) < 0)
    throw std::runtime_error("HDF5: cannot set collective transfers");
}

}  // namespace ksph::h5
