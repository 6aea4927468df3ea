# One test executable per module; each registers its GoogleTest cases with CTest.
include(GoogleTest)
# Tests run side by side (ctest -j): one OpenMP thread each unless a test sets its own, and
# no spin-waiting, so that two test processes do not starve each other's threads.
set(RUNOUT_TEST_ENV "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
add_subdirectory(core)
add_subdirectory(cli)
add_subdirectory(profiles)
