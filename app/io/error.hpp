#pragma once
// Errors of the output writers and readers.
#include <stdexcept>

namespace runout::io {

/// A file that cannot be written or read back. The message names the file and, where it
/// applies, the layer, dataset or attribute and what was expected.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace runout::io
