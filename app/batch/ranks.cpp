// app/batch/ranks.hpp with Open MPI, or one rank without it.
#include "app/batch/ranks.hpp"

#include <cstdlib>

#ifdef RUNOUT_HAVE_MPI
#include <mpi.h>
#endif

namespace runout::batch {

namespace {

// Started by an MPI launcher: Open MPI's mpirun sets OMPI_COMM_WORLD_SIZE, PMIx launchers
// PMIX_RANK, older PMI ones PMI_RANK.
bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (const char* s = std::getenv(v); s && *s) return true;
  return false;
}

Ranks& the_ranks() {
  static Ranks r;
  return r;
}

}  // namespace

MpiSession::MpiSession([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#ifdef RUNOUT_HAVE_MPI
  if (!launched_by_mpirun()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  Ranks& r = the_ranks();
  MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &r.size);
  MPI_Comm node;
  if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, r.rank, MPI_INFO_NULL, &node) ==
      MPI_SUCCESS) {
    MPI_Comm_size(node, &r.node_size);
    MPI_Comm_free(&node);
  }
  r.mpi = true;
#endif
}

MpiSession::~MpiSession() {
#ifdef RUNOUT_HAVE_MPI
  if (the_ranks().mpi) MPI_Finalize();
#endif
}

Ranks ranks() { return the_ranks(); }

bool built_with_mpi() {
#ifdef RUNOUT_HAVE_MPI
  return true;
#else
  return false;
#endif
}

void barrier() {
#ifdef RUNOUT_HAVE_MPI
  if (the_ranks().mpi) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

std::vector<std::string> gather_to_root(const std::string& text) {
  const Ranks& r = the_ranks();
  if (!r.mpi || r.size == 1) return {text};
#ifdef RUNOUT_HAVE_MPI
  int n = static_cast<int>(text.size());
  std::vector<int> sizes(r.root() ? r.size : 0);
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(sizes.size(), 0);
  int total = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    offsets[i] = total;
    total += sizes[i];
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Gatherv(text.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < sizes.size(); ++i) out.push_back(all.substr(offsets[i], sizes[i]));
  return out;
#else
  return {text};
#endif
}

void abort_all([[maybe_unused]] int code) {
#ifdef RUNOUT_HAVE_MPI
  if (the_ranks().mpi && the_ranks().size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
}

}  // namespace runout::batch
