#pragma once
// Writing an HDF5 file so that a full disk is an ordinary, reported error.
//
// HDF5 1.10 (Debian 12) cannot recover from a failed write: data it still caches go out
// when the last object closes, in C++ destructors that only print "H5Fclose failed", so a
// truncated file would be renamed as complete; and a failed H5Fclose frees the file but keeps
// its ID, so the library crashes when the process exits (HDFFV-11052, HDF5 pull request
// 2291, fixed in 1.14). tests/cli/full_disk.sh found both for run.h5. So HDF5 builds the file
// in memory (core driver, no backing store) and never writes to disk itself; its image is
// then written by write_via_temporary with checked POSIX writes.
#include <H5Cpp.h>

#include <filesystem>
#include <functional>
#include <string>

namespace runout::io {

/// Creates an HDF5 file in memory, calls fill(file), then writes the file's image to a
/// temporary beside `path` and renames it (atomic_file.hpp). Throws IoError naming `path`
/// and what failed (the message of a failed write gives the system's reason, e.g. "No space
/// left on device"); the temporary is removed then. H5::Exception from fill becomes an
/// IoError naming `path` and `what`. Memory: the file's size, twice while it is copied out.
void write_h5_file(const std::filesystem::path& path, const std::string& what,
                   const std::function<void(H5::H5File&)>& fill);

/// Writes n bytes to the file `tmp` (created or truncated) with POSIX write and close, every
/// result checked. Throws IoError naming `target` (the final name the bytes are for).
void write_bytes(const std::string& tmp, const void* data, std::size_t n,
                 const std::filesystem::path& target);

}  // namespace runout::io
