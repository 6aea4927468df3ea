#pragma once
// Running the built `runout` from a test (RUNOUT_EXE, a compile definition of the test
// target), and reading what it wrote.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace runout::test {

/// The whole file as a string (empty if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

#ifdef RUNOUT_EXE
/// Runs `runout ARGS` with its output in dir; returns the exit status (-1 if it did not
/// exit), stdout and stderr in out and err.
inline int run(const std::string& args, const std::filesystem::path& dir, std::string& out,
               std::string& err) {
  const std::filesystem::path o = dir / "cmd.stdout", e = dir / "cmd.stderr";
  const std::string cmd = std::string(RUNOUT_EXE) + " " + args + " >'" + o.string() + "' 2>'" +
                          e.string() + "'";
  const int status = std::system(cmd.c_str());
  out = slurp(o);
  err = slurp(e);
  std::filesystem::remove(o);
  std::filesystem::remove(e);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
#endif

/// A path in single quotes for the shell. (Built with +=: GCC 12 gives a false -Wrestrict
/// for "'" + std::string&&.)
inline std::string q(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

}  // namespace runout::test
