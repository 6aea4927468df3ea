# Micro-benchmarks (Google Benchmark). The side-by-side comparison with LAMMPS is
# bench/kernel_vs_lammps.py, which drives `runout bench`.
add_executable(runout_micro_kernel micro_kernel.cpp)
target_link_libraries(runout_micro_kernel PRIVATE runout::core runout::options benchmark::benchmark)
