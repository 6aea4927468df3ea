// Two CPUs for a two-thread micro-benchmark, and pinning a thread to one: from the command
// line (two CPU numbers) or the first two that this process may use. Header-only, for the
// programs in bench/ that measure what crosses between two cores.
#pragma once

#include <pthread.h>
#include <sched.h>

#include <cstdio>
#include <cstdlib>

namespace runout::bench {

inline bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

inline bool parse_cpu(const char* text, int& cpu) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 0 || v >= CPU_SETSIZE) return false;
  cpu = static_cast<int>(v);
  return true;
}

// The CPUs named by args[0] and args[1] (nargs == 2), or the first two allowed (nargs == 0).
// On bad input prints why, naming the program, and returns the exit code (1 or 2); else 0.
inline int cpu_pair(const char* prog, int nargs, char** args, int cpu[2]) {
  cpu[0] = cpu[1] = -1;
  if (nargs == 2) {
    for (int k = 0; k < 2; ++k)
      if (!parse_cpu(args[k], cpu[k])) {
        std::fprintf(stderr, "%s: CPU %d must be a CPU number, got '%s'\n", prog, k + 1, args[k]);
        return 2;
      }
  } else if (nargs == 0) {
    cpu_set_t allowed;
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) {
      std::perror(prog);
      return 1;
    }
    for (int c = 0, k = 0; c < CPU_SETSIZE && k < 2; ++c)
      if (CPU_ISSET(c, &allowed)) cpu[k++] = c;
  } else {
    std::fprintf(stderr, "%s: give two CPU numbers or none, got %d arguments\n", prog, nargs);
    return 2;
  }
  if (cpu[0] < 0 || cpu[1] < 0) {
    std::fprintf(stderr, "%s: needs two CPUs; this process may use one\n", prog);
    return 1;
  }
  if (cpu[0] == cpu[1]) {  // the two threads would take turns on one CPU, a time slice each
    std::fprintf(stderr, "%s: the two CPUs must differ, got %d twice\n", prog, cpu[0]);
    return 2;
  }
  return 0;
}

}  // namespace runout::bench
