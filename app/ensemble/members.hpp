#pragma once
// The members of a hazard ensemble: the scenario's [ensemble] section (docs/maps.md) names
// options and values as `runout study --vary` does (app/study/vary.hpp); every combination
// (or, with zip, the values paired in order) is one member, a scenario of its own made from
// the scenario file's text with those options set, and checked exactly as a scenario file.
// A member cannot vary the transects, [map] or [ensemble] (every member is mapped on the
// same transects and grid), nor output.arrival_threshold_m (one threshold for the map).
#include <memory>
#include <string>
#include <vector>

#include "app/scenario/scenario.hpp"
#include "app/study/vary.hpp"

namespace runout::ensemble {

struct Member {
  int number = 0;      ///< 1-based, in the order of the combinations
  std::string label;   ///< "bond_strength_factor=0.7"
  std::string folder;  ///< under DIR/ensemble/
  std::vector<study::Setting> settings;
  std::shared_ptr<const scenario::Scenario> scenario;
};

/// The members of `base`'s [ensemble] (none without one). Reads base.file again for its
/// text. Throws core::InputError naming the file, the entry ("ensemble.vary[1]"), the key or
/// value and what is valid, before anything runs.
std::vector<Member> members_of(const scenario::Scenario& base);

}  // namespace runout::ensemble
