// The 3D instantiation of the run loop (one translation unit per dimension).
#include "app/run_dimension.hpp"

namespace ksph {
template int run_dimension<3>(SceneDoc&, Scene&, const SceneKind&, const RunRequest&);
}
