#pragma once
// Writing output files safely: everything goes to a temporary name in the same folder and
// is renamed when complete, so a file that exists is never half-written.
#include <filesystem>
#include <functional>
#include <ostream>

namespace runout::app {

/// Calls write(stream) on a temporary file beside `path`, then renames it to `path`.
/// Throws std::runtime_error naming the file if it cannot be written (full disk ...);
/// the temporary is removed then.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write);

/// Creates the folder (and parents); throws std::runtime_error naming it on failure.
void make_output_dir(const std::filesystem::path& dir);

}  // namespace runout::app
