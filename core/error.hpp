#pragma once
// Errors the kernel reports to its caller. The kernel never prints: it throws, and the
// application decides how to tell the user.
#include <stdexcept>
#include <string>

namespace runout::core {

/// Invalid input to the kernel (bad particle or wall data, unstable time step ...).
/// The message names the item, the value and what would be valid.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace runout::core
