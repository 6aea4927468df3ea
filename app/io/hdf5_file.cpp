#include "app/io/hdf5_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "app/io/atomic_file.hpp"
#include "app/io/hdf5_util.hpp"

namespace runout::io {

void write_bytes(const std::string& tmp, const void* data, std::size_t n,
                 const std::filesystem::path& target) {
  auto fail = [&](const std::string& step, int err) {
    return IoError(target.string() + ": " + step + ": " + std::strerror(err) +
                   (err == ENOSPC || err == EFBIG || err == EDQUOT ? " (disk full?)" : "") +
                   "; nothing was written");
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw fail("cannot create " + tmp, errno);
  const auto* p = static_cast<const char*>(data);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, p + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {  // 0 cannot happen for a regular file; treat it as a failure, not a loop
      const int err = w < 0 ? errno : EIO;
      ::close(fd);
      throw fail("write failed after " + std::to_string(done) + " of " + std::to_string(n) +
                     " bytes",
                 err);
    }
    done += static_cast<std::size_t>(w);
  }
  // close() can report a deferred write error (NFS, quotas): checked as well.
  if (::close(fd) != 0) throw fail("closing the file failed", errno);
}

void write_h5_file(const std::filesystem::path& path, const std::string& what,
                   const std::function<void(H5::H5File&)>& fill) {
  H5::Exception::dontPrint();
  std::vector<unsigned char> image;
  h5::guard(path, what, [&] {
    const std::lock_guard<std::recursive_mutex> lock(h5::file_mutex());
    H5::FileAccPropList fapl;
    // Core driver, grown 16 MiB at a time, no backing store: nothing is written to disk.
    fapl.setCore(16u << 20, false);
    H5::H5File f(path.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, fapl);
    fill(f);
    f.flush(H5F_SCOPE_GLOBAL);
    const ssize_t n = H5Fget_file_image(f.getId(), nullptr, 0);
    if (n < 0) throw IoError(path.string() + ": " + what + ": cannot get the file's image");
    image.resize(static_cast<std::size_t>(n));
    if (H5Fget_file_image(f.getId(), image.data(), image.size()) != n)
      throw IoError(path.string() + ": " + what + ": cannot copy the file's image");
    f.close();  // in memory: frees the core driver's copy
  });
  write_via_temporary(path, [&](const std::string& tmp) {
    write_bytes(tmp, image.data(), image.size(), path);
  });
}

}  // namespace runout::io
