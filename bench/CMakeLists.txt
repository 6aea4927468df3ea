# Micro-benchmarks (Google Benchmark). The side-by-side comparison with LAMMPS is
# bench/kernel_vs_lammps.py, which drives `runout bench`.
add_executable(runout_micro_kernel micro_kernel.cpp)
target_link_libraries(runout_micro_kernel PRIVATE runout::core runout::options benchmark::benchmark)
# What a region, a barrier and the kernel's own team waits cost (core/team_sync.hpp).
add_executable(runout_team_sync_cost team_sync_cost.cpp)
target_link_libraries(runout_team_sync_cost PRIVATE runout::core)
# A sparse scene (fewer than parallel_min pairs) on 1 thread and on a team.
add_executable(runout_sparse_team sparse_team.cpp)
target_link_libraries(runout_sparse_team PRIVATE runout::core)
# The host's core-to-core round trip of a cache line (recorded by kernel_vs_lammps.py).
find_package(Threads REQUIRED)
add_executable(runout_core_to_core core_to_core.cpp)
target_link_libraries(runout_core_to_core PRIVATE Threads::Threads)
# When the host takes each vCPU away, and whether both at once (bench/RESULTS.md, 2026-12-24 evening).
add_executable(runout_cpu_gaps cpu_gaps.cpp)
target_link_libraries(runout_cpu_gaps PRIVATE Threads::Threads)
# The re-ordering's gather and copy on two threads: halves of one set of arrays against a
# set each (Particles::reorder_part(); bench/RESULTS.md, 2026-12-24 morning).
add_executable(runout_halves_copy halves_copy.cpp)
target_link_libraries(runout_halves_copy PRIVATE Threads::Threads)
# The figures' PNG writer against Cairo's (app/io/png_file.hpp; bench/RESULTS.md, 2026-12-25).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_executable(runout_png_writer png_writer.cpp)
target_link_libraries(runout_png_writer PRIVATE runout::io_png PkgConfig::CAIRO)
