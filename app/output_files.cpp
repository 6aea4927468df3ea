#include "app/output_files.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace runout::app {

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write) {
  auto tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path.string() + ": cannot create the file");
    try {
      write(out);
    } catch (...) {  // the caller's writer failed: leave nothing behind, pass its error on
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw;
    }
    out.flush();
    // close() too: it can report what flush() did not (a deferred write error).
    if (out) out.close();
    if (!out) {
      // iostreams keep no error code; errno still holds the failed write's reason when it
      // is one of these (tests/cli/full_disk.sh: EFBIG), and is not trusted otherwise.
      const int err = errno;
      const bool known = err == ENOSPC || err == EFBIG || err == EDQUOT || err == EIO;
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(path.string() + ": write failed" +
                               (known ? std::string(": ") + std::strerror(err) : std::string()) +
                               " (disk full?); nothing was written");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot rename the finished file: " + ec.message());
  }
}

void make_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the output folder: " + ec.message());
}

}  // namespace runout::app
