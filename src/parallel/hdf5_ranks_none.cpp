// parallel/hdf5_ranks.hpp without parallel HDF5: one process writes each file.
#include <stdexcept>

#include "parallel/hdf5_ranks.hpp"

namespace ksph::h5 {

bool ranks_write_together() { return false; }
void open_on_all_ranks(hid_t) { throw std::logic_error("this build has no parallel HDF5"); }
void write_collectively(hid_t) { throw std::logic_error("this build has no parallel HDF5"); }

}  // namespace ksph::h5
