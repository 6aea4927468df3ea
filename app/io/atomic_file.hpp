#pragma once
// Files written by libraries that open the path themselves (GDAL, HDF5, Cairo): they are
// written under a temporary name in the same folder and renamed when complete, like
// app/output_files.hpp's write_atomically does for streams, so a file that exists is never
// half-written.
#include <filesystem>
#include <functional>
#include <string>

namespace runout::io {

/// dir/stem.tmp-PID.ext for dir/stem.ext: the extension is kept because GDAL checks it
/// (the GeoPackage driver warns about any other than .gpkg).
std::filesystem::path temporary_beside(const std::filesystem::path& path);

/// Calls write(temporary path), then renames the temporary to `path`. If write throws, or
/// the rename fails, the temporary (and SQLite side files) is removed and IoError naming
/// `path` is thrown (write's own exceptions are passed on).
void write_via_temporary(const std::filesystem::path& path,
                         const std::function<void(const std::string& tmp)>& write);

}  // namespace runout::io
