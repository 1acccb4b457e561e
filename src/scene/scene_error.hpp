#pragma once
// An error in a scene file: names the file, the line, the key and what was expected.
#include <stdexcept>
#include <string>

namespace ksph {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ksph
