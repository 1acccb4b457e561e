// The 1D instantiation of the run loop (one translation unit per dimension).
#include "app/run_dimension.hpp"

namespace ksph {
template int run_dimension<1>(SceneDoc&, Scene&, const SceneKind&, const RunRequest&);
}
