// The run digest (app/run/run_transect.hpp): the key under which `runout run --resume`,
// `runout map` and `runout study` reuse a finished transect. Options that cannot change a
// transect's numbers must leave it alone (else raising a limit or the thread count runs
// every transect again); every option that does change them must change it (else a result
// of other inputs is reused). Each case below is the base scenario with one option set.
#include <gtest/gtest.h>

#include <string>

#include "app/run/run_transect.hpp"
#include "scenario_fixture.hpp"

namespace runout::run {
namespace {

using scenario::testing::base_sections;
using scenario::testing::join;
using scenario::testing::load_text;

// The digest of transect "a" with `extra` added to the section `name` (created if absent).
std::string digest_with(const std::string& name, const std::string& extra) {
  auto sections = base_sections();
  std::string& s = sections["5" + name];
  if (s.empty()) s = "[" + name + "]\n";
  s += extra + "\n";
  return run_digest(load_text(join(sections)), "a");
}

TEST(RunDigest, OptionsThatCannotChangeTheNumbersLeaveItAlone) {
  const std::string base = run_digest(load_text(join(base_sections())), "a");
  EXPECT_EQ(digest_with("run", "threads = 2"), base);  // results do not depend on it
  EXPECT_EQ(digest_with("run", "checkpoint_every_s = 5.0"), base);
  EXPECT_EQ(digest_with("run", "max_particles = 300"), base);  // a limit, checked up front
  EXPECT_EQ(digest_with("output", "directory = \"elsewhere\""), base);
  EXPECT_EQ(digest_with("output", "max_snapshot_bytes = 1000000"), base);
}

TEST(RunDigest, OptionsThatChangeTheNumbersChangeIt) {
  const std::string base = run_digest(load_text(join(base_sections())), "a");
  EXPECT_NE(run_digest(load_text(join(base_sections())), "b"), base);  // another transect
  EXPECT_NE(digest_with("run", "duration_s = 120.0"), base);
  EXPECT_NE(digest_with("run", "seed = 7"), base);
  EXPECT_NE(digest_with("output", "record_every_s = 0.05"), base);  // what is recorded
  EXPECT_NE(digest_with("output", "arrival_threshold_m = 0.2"), base);
  auto sections = base_sections();
  sections["3materials"] = "[materials.soil]\ndmin_m = 0.1\ndmax_m = 0.25\n";
  EXPECT_NE(run_digest(load_text(join(sections)), "a"), base);
}

}  // namespace
}  // namespace runout::run
