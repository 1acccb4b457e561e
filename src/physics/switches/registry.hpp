#pragma once
// The viscosity switches a scene may name, one line each in with_switch(). A
// new switch is a header in this folder (its name, default parameters,
// whether it keeps a rate for the drift, and update()) plus its line here.
//   with_switch(s, [&](auto sw) { using S = decltype(sw); ... S::update(...) ... });
// (host code only: no device lambda may be written inside the generic lambda)
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics/switches/cullen_dehnen.hpp"
#include "physics/switches/morris_monaghan.hpp"

namespace ksph {

enum class ViscositySwitch { None, MorrisMonaghan, CullenDehnen };

template <class F>
decltype(auto) with_switch(ViscositySwitch s, F&& f) {
  switch (s) {
    case ViscositySwitch::MorrisMonaghan:
      return f(MorrisMonaghanSwitch{});
    case ViscositySwitch::CullenDehnen:
      return f(CullenDehnenSwitch{});
    case ViscositySwitch::None:
      break;
  }
  throw std::invalid_argument("no viscosity switch to dispatch on");
}

inline constexpr ViscositySwitch kAllSwitches[] = {ViscositySwitch::MorrisMonaghan,
                                                   ViscositySwitch::CullenDehnen};

inline const char* switch_name(ViscositySwitch s) {
  return s == ViscositySwitch::None ? "none" : with_switch(s, [](auto sw) { return decltype(sw)::name; });
}
// "none" and every switch's name; the switch of a name.
inline std::vector<std::string> switch_names() {
  std::vector<std::string> names{"none"};
  for (ViscositySwitch s : kAllSwitches) names.push_back(switch_name(s));
  return names;
}
inline std::optional<ViscositySwitch> switch_of_name(const std::string& name) {
  if (name == "none") return ViscositySwitch::None;
  for (ViscositySwitch s : kAllSwitches)
    if (name == switch_name(s)) return s;
  return std::nullopt;
}

// The defaults of a switch's parameters (what a scene leaves out).
struct SwitchDefaults {
  double alpha_initial, alpha_min, alpha_max, decay;
  bool has_rate;
};
inline SwitchDefaults switch_defaults(ViscositySwitch s) {
  return with_switch(s, [](auto sw) {
    using S = decltype(sw);
    return SwitchDefaults{S::alpha_initial, S::alpha_min, S::alpha_max, S::decay, S::has_rate};
  });
}

}  // namespace ksph
