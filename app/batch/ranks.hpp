#pragma once
// The ranks of a batch: one process when runout is started on its own, every rank of the MPI
// job when it is started by `mpirun` (Open MPI). Transect runs are spread over the ranks
// (app/batch/transect_batch.hpp); rank 0 alone assembles and writes the maps.
//
// MPI is joined only when the process was launched by an MPI starter (the environment holds
// OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK) and the build has MPI (RUNOUT_HAVE_MPI, when
// CMake found Open MPI); otherwise there is one rank and no MPI call is ever made, so the
// serial tool starts as fast as without MPI and needs no MPI runtime.
#include <string>
#include <vector>

namespace runout::batch {

/// Starts MPI (MPI_Init_thread, funneled: only the main thread calls MPI; OpenMP threads do
/// not) when launched by mpirun, and finalises it when destroyed. One per process, in main().
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

/// This process's place in the batch (rank 0 of 1 without MPI).
struct Ranks {
  int rank = 0;
  int size = 1;
  int node_size = 1;  ///< ranks on this machine (MPI_COMM_TYPE_SHARED), who share its memory
  bool mpi = false;  ///< MPI was started (launched by mpirun, MPI built in)
  [[nodiscard]] bool root() const { return rank == 0; }
  /// Whether job `index` of a list is run here: round robin, job i on rank i mod size.
  [[nodiscard]] bool owns(std::size_t index) const {
    return static_cast<int>(index % static_cast<std::size_t>(size)) == rank;
  }
};

/// The batch this process belongs to.
Ranks ranks();

/// Whether the build has MPI (for --help texts and reports).
bool built_with_mpi();

/// Waits for every rank (no-op with one rank).
void barrier();

/// Every rank's `text`, in rank order, on rank 0; an empty list on the other ranks.
std::vector<std::string> gather_to_root(const std::string& text);

/// Ends every rank of the job with `code` after an error on one of them, so that no rank
/// waits for ever in a collective call the failed rank will not reach. Returns only with
/// one rank (without MPI or with one process).
void abort_all(int code);

}  // namespace runout::batch
