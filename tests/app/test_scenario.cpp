// The shipped scenarios load, defaults are applied, and materials convert to the kernel's.
#include <gtest/gtest.h>

#include <algorithm>

#include "app/scenario/scenario.hpp"
#include "core/simulation.hpp"
#include "scenario_fixture.hpp"

namespace runout::scenario {
namespace {

using testing::base_sections;
using testing::join;
using testing::load_text;
using testing::source_dir;

Scenario load_shipped(const std::string& name) {
  return load_scenario(source_dir() / "scenarios" / name);
}

TEST(Scenario, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() / "scenarios")) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW({
      try {
        load_scenario(e.path());
      } catch (const ScenarioError& err) {
        ADD_FAILURE() << err.what();
        throw;
      }
    });
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(Scenario, MalinDefaultValues) {
  const Scenario s = load_shipped("malin.toml");
  EXPECT_EQ(s.site.name, "Malin");
  EXPECT_EQ(s.site.crs, "EPSG:32643");
  ASSERT_EQ(s.transects.size(), 1u);
  ASSERT_TRUE(s.transects[0].csv);
  EXPECT_EQ(*s.transects[0].csv, (source_dir() / "data" / "malin_profile_inferred.csv")
                                     .lexically_normal());
  const MaterialSpec& m = s.material("malin_field");
  EXPECT_EQ(m.density_kg_m3, 1570.0);
  EXPECT_EQ(m.porosity, 0.15);
  EXPECT_EQ(m.fric, 0.3);
  EXPECT_EQ(m.dp_nratio, 0.2);
  EXPECT_EQ(m.emod_pa, 20e6);
  EXPECT_EQ(m.kratio, 2.0);
  EXPECT_EQ(m.pb_emod_pa, 20e6);
  EXPECT_EQ(m.pb_coh_pa, 27e3);
  EXPECT_EQ(m.pb_ten_pa, 153e3);
  EXPECT_EQ(m.pb_fa_deg, 10.0);
  EXPECT_EQ(m.gap_m, 0.1);
  // The default resolution is the knee of docs/speed-vs-error.md (0.5-0.8 m), finer than
  // the paper's Table 3 (0.6-1.0 m); exact values, as the file states them.
  EXPECT_EQ(m.dmin_m, 0.5);
  EXPECT_EQ(m.dmax_m, 0.8);
  // The bond weakening bracketed at this size (seed 1): 0.9 stands, 0.8 fails.
  EXPECT_EQ(s.trigger.bond_strength_factor, 0.8);
  ASSERT_TRUE(s.slope);
  EXPECT_EQ(s.slope->material, "malin_field");
  EXPECT_EQ(s.slope->soil_thickness_m, 1.5);
  EXPECT_GE(s.slope->lateral_convergence, 1.0);
  EXPECT_EQ(s.trigger.kind, Trigger::Kind::Saturation);
  EXPECT_EQ(s.run.duration_s, 100.0);
  EXPECT_GT(s.run.stop_ke_fraction, 0.0);

  ASSERT_EQ(s.markers.size(), 3u);
  const Marker& village = s.markers[0];
  EXPECT_EQ(village.name, "village");
  EXPECT_EQ(village.begin_m(), 230.0);
  EXPECT_EQ(village.end_m(), 310.0);
  EXPECT_EQ(village.field_depth_m, 7.0);
  ASSERT_TRUE(village.field_depth_range_m);
  EXPECT_EQ((*village.field_depth_range_m)[0], 6.0);
  EXPECT_EQ((*village.field_depth_range_m)[1], 8.0);
  EXPECT_EQ(s.markers[1].name, "road");
  EXPECT_EQ(s.markers[1].station_m, 220.0);
  EXPECT_EQ(s.markers[2].name, "nala");
  EXPECT_EQ(s.markers[2].begin_m(), 365.0);
  EXPECT_EQ(s.markers[2].end_m(), 370.0);
}

TEST(Scenario, PaperResolutionDiffersOnlyInParticleSizesAndOutput) {
  const Scenario knee = load_shipped("malin.toml");
  const Scenario paper = load_shipped("malin-paper.toml");
  EXPECT_EQ(paper.material("malin_field").dmin_m, 0.6);
  EXPECT_EQ(paper.material("malin_field").dmax_m, 1.0);
  // The trigger's bond weakening is back-analysed per resolution (docs/malin.md: the
  // smallest weakening tested that fails each packing), so it differs too.
  EXPECT_EQ(knee.trigger.bond_strength_factor, 0.8);
  EXPECT_EQ(paper.trigger.bond_strength_factor, 0.6);
  nlohmann::json a = knee.resolved, b = paper.resolved;
  for (auto* j : {&a, &b}) {
    (*j)["trigger"].erase("bond_strength_factor");
    (*j)["materials"]["malin_field"].erase("dmin_m");
    (*j)["materials"]["malin_field"].erase("dmax_m");
    (*j)["output"].erase("directory");
    (*j)["site"].erase("description");
    j->erase("file");
  }
  EXPECT_EQ(a, b) << nlohmann::json::diff(a, b).dump(1);
}

// malin-site.toml (`make demo`) keeps the coarser 0.8-1.2 m demo resolution for speed, and
// its header says it otherwise matches malin.toml in material and trigger: checked here
// (stations and markers, shifted by 150 m, are checked in tests/maps/test_malin_site.cpp).
TEST(Scenario, DemoSiteIsCoarserThanTheDefaultAndOtherwiseItsMaterialAndTrigger) {
  const Scenario knee = load_shipped("malin.toml");
  const Scenario site = load_shipped("malin-site.toml");
  EXPECT_EQ(site.material("malin_field").dmin_m, 0.8);
  EXPECT_EQ(site.material("malin_field").dmax_m, 1.2);
  EXPECT_GT(site.material("malin_field").dmin_m, knee.material("malin_field").dmin_m);
  nlohmann::json a = knee.resolved["materials"], b = site.resolved["materials"];
  for (auto* j : {&a, &b}) {
    (*j)["malin_field"].erase("dmin_m");
    (*j)["malin_field"].erase("dmax_m");
  }
  EXPECT_EQ(a, b) << nlohmann::json::diff(a, b).dump(1);
  EXPECT_EQ(knee.resolved["trigger"], site.resolved["trigger"]);
  EXPECT_EQ(knee.resolved["run"], site.resolved["run"]);
}

TEST(Scenario, BiaxialScenariosCarryTheirTable) {
  const Scenario lab = load_shipped("malin-biaxial-lab.toml");
  ASSERT_TRUE(lab.calibration);
  EXPECT_FALSE(lab.slope);
  EXPECT_TRUE(lab.transects.empty());
  EXPECT_EQ(lab.calibration->confinements_pa, (std::vector<double>{50e3, 100e3, 150e3}));
  EXPECT_EQ(lab.calibration->target_c_pa, 36e3);
  EXPECT_EQ(lab.calibration->target_phi_deg, 22.0);
  const MaterialSpec& m = lab.material(lab.calibration->material);
  EXPECT_EQ(m.arr_f0_n, 0.555);
  EXPECT_EQ(m.arr_d0_m, 0.003);
  EXPECT_EQ(m.dmin_m, 0.002);
  EXPECT_EQ(m.dmax_m, 0.004);
  EXPECT_EQ(m.emod_pa, 2e6);
  EXPECT_FALSE(m.bonded());

  const Scenario field = load_shipped("malin-biaxial-field.toml");
  ASSERT_TRUE(field.calibration);
  const MaterialSpec& f = field.material(field.calibration->material);
  EXPECT_TRUE(f.bonded());
  EXPECT_FALSE(f.attractive());
  // The same material as the runout at paper resolution.
  const Scenario paper = load_shipped("malin-paper.toml");
  EXPECT_EQ(field.resolved["materials"]["malin_field"], paper.resolved["materials"]["malin_field"]);
}

TEST(Scenario, DefaultsAreTheDeclaredOnes) {
  const Scenario s = load_text(join(base_sections()));
  const core::Material km{};
  const core::Settings ks{};
  const MaterialSpec& m = s.material("soil");
  EXPECT_EQ(m.density_kg_m3, km.density);
  EXPECT_EQ(m.law, core::ContactLaw::Linear);
  EXPECT_EQ(m.emod_pa, km.emod);
  EXPECT_EQ(m.fric, km.fric);
  EXPECT_EQ(m.porosity, 0.15);
  EXPECT_EQ(m.pb_emod_pa, 0.0);
  EXPECT_EQ(s.run.duration_s, 100.0);
  EXPECT_EQ(s.run.dt_s, ks.dt);
  EXPECT_EQ(s.run.dt_safety, ks.dt_safety);
  EXPECT_EQ(s.run.skin_m, 0.0);  // 0.2 x the largest radius (run_transect.cpp)
  EXPECT_EQ(s.run.local_damping, ks.local_damping);
  EXPECT_EQ(s.run.gravity_m_s2, -ks.gravity_y);
  EXPECT_EQ(s.run.threads, 0);
  EXPECT_EQ(s.run.seed, 1u);
  EXPECT_EQ(s.trigger.kind, Trigger::Kind::Saturation);
  EXPECT_EQ(s.trigger.bond_strength_factor, 1.0);
  ASSERT_TRUE(s.slope);
  EXPECT_EQ(s.slope->zone_breaks_deg, (std::vector<double>{15, 25, 35}));
  EXPECT_EQ(s.slope->erodible_from_m, 10.0);  // = source_to_m
  EXPECT_FALSE(s.slope->erodible_to_m);
  EXPECT_EQ(s.slope->grid_column_m, 10.0);
  EXPECT_EQ(s.output.directory, testing::work_folder() / "runout-out");
  EXPECT_EQ(s.output.snapshot_times_s, (std::vector<double>{10, 25, 50, 100}));
  EXPECT_EQ(s.transects[0].spacing_m, 1.0);
  EXPECT_FALSE(s.calibration);
  EXPECT_TRUE(s.markers.empty());

  // Every declared option of every section in the file is in the resolved record, with the
  // default where it was not given.
  for (const auto& spec : scenario_schema()) {
    if (spec.kind != SectionSpec::Table || !s.resolved.contains(spec.name)) continue;
    for (const auto& o : spec.options) {
      SCOPED_TRACE(o.key);
      ASSERT_TRUE(s.resolved[spec.name].contains(std::string(o.leaf())));
    }
  }
  EXPECT_EQ(s.resolved["run"]["dt_safety"], ks.dt_safety);
  EXPECT_EQ(s.resolved["materials"]["soil"]["law"], "linear");
}

TEST(Scenario, IntegersAreAcceptedForNumbers) {
  auto sec = base_sections();
  sec["5run"] = "[run]\nduration_s = 30\nthreads = 2\n";
  sec["6output"] = "[output]\nsnapshot_times_s = [1, 2.5, 30]\n";
  const Scenario s = load_text(join(sec));
  EXPECT_EQ(s.run.duration_s, 30.0);
  EXPECT_EQ(s.run.threads, 2);
  EXPECT_EQ(s.output.snapshot_times_s, (std::vector<double>{1, 2.5, 30}));
}

TEST(Scenario, ToKernelLinear) {
  const Scenario s = load_shipped("malin.toml");
  const KernelMaterial k = to_kernel(s.material("malin_field"));
  EXPECT_EQ(k.law, core::ContactLaw::Linear);
  EXPECT_EQ(k.material.name, "malin_field");
  EXPECT_EQ(k.material.density, 1570.0);
  EXPECT_EQ(k.material.emod, 20e6);
  EXPECT_EQ(k.material.kratio, 2.0);
  EXPECT_EQ(k.material.fric, 0.3);
  EXPECT_EQ(k.material.dp_nratio, 0.2);
  // Table 3's parallel bond goes to the kernel's bond part.
  EXPECT_TRUE(k.unsupported.empty());
  EXPECT_EQ(k.material.pb_emod, 20e6);
  EXPECT_EQ(k.material.pb_kratio, 2.0);
  EXPECT_EQ(k.material.pb_coh, 27e3);
  EXPECT_EQ(k.material.pb_ten, 153e3);
  EXPECT_EQ(k.material.pb_fa_deg, 10.0);

  const Scenario lab = load_shipped("malin-biaxial-lab.toml");
  const KernelMaterial a = to_kernel(lab.material("malin_lab"));
  // Table 2's attraction goes to the kernel's attraction part.
  EXPECT_TRUE(a.unsupported.empty());
  EXPECT_EQ(a.material.arr_f0, lab.material("malin_lab").arr_f0_n);
  EXPECT_EQ(a.material.arr_d0, lab.material("malin_lab").arr_d0_m);
  EXPECT_GT(a.material.arr_f0, 0.0);
  EXPECT_EQ(k.material.arr_f0, 0.0);
}

TEST(Scenario, ToKernelHooke) {
  auto sec = base_sections();
  sec["3materials"] =
      "[materials.soil]\nlaw = \"hooke\"\nkn_n_m = 1e6\nkt_n_m = 5e5\ngamma_n_per_s = 10\n"
      "rr_fric = 0.1\nkroll_n_m = 2e5\ndmin_m = 0.1\ndmax_m = 0.2\n";
  const Scenario s = load_text(join(sec));
  const KernelMaterial k = to_kernel(s.material("soil"));
  EXPECT_EQ(k.law, core::ContactLaw::Hooke);
  EXPECT_EQ(k.material.kn, 1e6);
  EXPECT_EQ(k.material.kt, 5e5);
  EXPECT_EQ(k.material.gamma_n, 10.0);
  EXPECT_EQ(k.material.rr_fric, 0.1);
  EXPECT_EQ(k.material.kroll, 2e5);
  EXPECT_TRUE(k.unsupported.empty());
}

TEST(Scenario, DemTransect) {
  auto sec = base_sections();
  sec["2transects"] =
      "[[transects]]\nid = \"a\"\ndem = \"p.csv\"\nlines = \"p.csv\"\nspacing_m = 2.5\n";
  const Scenario s = load_text(join(sec));
  ASSERT_EQ(s.transects.size(), 1u);
  EXPECT_FALSE(s.transects[0].csv);
  EXPECT_EQ(*s.transects[0].dem, testing::work_folder() / "p.csv");
  EXPECT_EQ(s.transects[0].spacing_m, 2.5);
}

TEST(Scenario, MapSection) {
  // Defaults when [map] is absent: the DEM's grid, 50 m support, the bundled rules.
  const Scenario d = load_text(join(base_sections()));
  EXPECT_EQ(d.map.cell_size_m, 0.0);
  EXPECT_EQ(d.map.support_distance_m, 50.0);
  EXPECT_FALSE(d.map.intensity_rules);
  EXPECT_FALSE(d.map.field_file);
  EXPECT_EQ(d.map.arrival_threshold_m, 0.5);  // output.arrival_threshold_m's default
  auto sec = base_sections();
  sec["5map"] = "[map]\ncell_size_m = 5\nsupport_distance_m = 80.0\nintensity_rules = "
                "\"p.csv\"\nimpact_threshold_m = 0.2\n"
                "deposit_threshold_m = 0.1\n";
  const Scenario s = load_text(join(sec));
  EXPECT_EQ(s.map.cell_size_m, 5.0);
  EXPECT_EQ(s.map.support_distance_m, 80.0);
  EXPECT_EQ(*s.map.intensity_rules, testing::work_folder() / "p.csv");
  EXPECT_EQ(s.map.impact_threshold_m, 0.2);
  EXPECT_EQ(s.map.deposit_threshold_m, 0.1);
  EXPECT_EQ(s.resolved["map"]["support_distance_m"], 80.0);
}

}  // namespace
}  // namespace runout::scenario
