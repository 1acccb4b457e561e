#pragma once
// What a viscosity switch (physics/switches/*.hpp) reads besides the particle's
// attributes when it updates an active particle after the density pass.
#include "physics/fluid_views.hpp"

namespace ksph {

struct SwitchState {
  Real alpha_min, alpha_max, decay;
  Real support;      // kernel support in units of h (H = support h)
  Real dt;           // time since the particle's last force evaluation (0: none before)
  Real divv_before;  // its div v then
};

}  // namespace ksph
