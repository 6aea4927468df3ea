#pragma once
// Errors of the profiles module.
#include <stdexcept>

namespace runout::profiles {

/// Invalid profile, geometry or packing input. The message names the source (file and
/// line, or station), the offending value and what would be valid.
class ProfileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace runout::profiles
