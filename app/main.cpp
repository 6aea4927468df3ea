// runout: debris-flow runout from slope cross-sections with a 2D DEM.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "app/batch/ranks.hpp"
#include "app/calibrate/cmd_calibrate.hpp"
#include "app/cmd_bench.hpp"
#include "app/cmd_help.hpp"
#include "app/cmd_map.hpp"
#include "app/cmd_prepare.hpp"
#include "app/cmd_run.hpp"
#include "app/cmd_study.hpp"
#include "app/cmd_transect.hpp"
#include "app/cmd_validate.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  // Large arrays (particle state, contact lists) are mapped directly and returned to the
  // system when freed: resident memory then follows what the solver holds, not glibc's
  // high-water mark after a contact-list rebuild.
  mallopt(M_MMAP_THRESHOLD, 256 << 10);
  // Joins the MPI job when started by mpirun (app/batch/ranks.hpp); a no-op otherwise.
  runout::batch::MpiSession mpi(argc, argv);
  CLI::App app{"runout: debris-flow runout and hazard maps from slope cross-sections (2D DEM)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "runout 0.1.0");
  runout::app::add_bench_command(app);
  runout::app::add_calibrate_command(app);
  runout::app::add_help_command(app);
  runout::app::add_map_command(app);
  runout::app::add_prepare_command(app);
  runout::app::add_run_command(app);
  runout::app::add_study_command(app);
  runout::app::add_transect_command(app);
  runout::app::add_validate_command(app);
  // Only `runout map` spreads its work over MPI ranks; any other command started by mpirun
  // would run N times over the same files. Every rank checks alike, so none is left waiting.
  if (const auto rk = runout::batch::ranks(); rk.size > 1) {
    std::string command;
    for (int i = 1; i < argc && command.empty(); ++i)
      if (argv[i][0] != '-') command = argv[i];
    if (command != "map") {
      if (rk.root())
        std::cerr << "runout: invalid input: `runout " << command << "` was started by mpirun "
                  << "with " << rk.size << " ranks, but only `runout map` runs over MPI ranks; "
                  << "run it without mpirun\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const runout::maps::ValidationError& e) {
    std::cerr << "runout: invalid input: " << e.what() << "\n";
    runout::batch::abort_all(2);  // with several MPI ranks: no rank left waiting for this one
    return 2;
  } catch (const runout::core::InputError& e) {
    std::cerr << "runout: invalid input: " << e.what() << "\n";
    runout::batch::abort_all(2);
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "runout: error: " << e.what() << "\n";
    runout::batch::abort_all(1);
    return 1;
  }
  return 0;
}
