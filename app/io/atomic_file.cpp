#include "app/io/atomic_file.hpp"

#include <unistd.h>

#include <system_error>

#include "app/io/error.hpp"

namespace runout::io {

namespace {

void remove_quietly(const std::filesystem::path& tmp) noexcept {
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  for (const char* side : {"-journal", "-wal", "-shm"}) {
    auto p = tmp;
    p += side;
    std::filesystem::remove(p, ec);
  }
}

}  // namespace

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  std::filesystem::path tmp = path.parent_path();
  tmp /= path.stem().string() + ".tmp-" + std::to_string(::getpid()) + path.extension().string();
  return tmp;
}

void write_via_temporary(const std::filesystem::path& path,
                         const std::function<void(const std::string& tmp)>& write) {
  const std::filesystem::path tmp = temporary_beside(path);
  remove_quietly(tmp);
  try {
    write(tmp.string());
  } catch (...) {
    remove_quietly(tmp);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    remove_quietly(tmp);
    throw IoError(path.string() + ": cannot rename the finished file: " + ec.message());
  }
}

}  // namespace runout::io
