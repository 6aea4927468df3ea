#pragma once
// Ensembles: per-cell probabilities of exceeding each intensity class over the members of an
// ensemble (hazard-practice.md: "ensembles give per-cell exceedance probabilities"). Each
// member is one complete map (its own runs of every transect, rasterised on the common grid);
// a cell's probability of reaching class c is the fraction of members whose class there is
// c or more severe. Members are weighted equally: a grid or a sample of the varied options
// stands for equally likely cases, as the user declares them. Classes are compared by code
// (codes increase with severity, maps/intensity.hpp).
#include <cstdint>
#include <vector>

#include "maps/intensity.hpp"

namespace runout::maps {

/// Counts, cell by cell, how many members assess the cell and how many reach each class.
class ExceedanceCounter {
 public:
  ExceedanceCounter(const IntensityRules& rules, std::size_t cells);

  /// One member's class raster (codes; kClassNodata = not assessed). Throws MapError when its
  /// size is not the grid's, or a code is not 0 or a code of the rules.
  void add(const std::vector<std::uint8_t>& classes);

  [[nodiscard]] std::size_t members() const { return members_; }
  /// The class codes, increasing: one probability raster each.
  [[nodiscard]] const std::vector<std::uint8_t>& codes() const { return codes_; }
  /// Probability [0, 1] that the class is at least codes()[k]: the members reaching it over
  /// the members that assess the cell; kNodata (maps/rasterise.hpp) where none assesses it.
  [[nodiscard]] std::vector<double> probability(std::size_t k) const;
  /// How many members assess each cell.
  [[nodiscard]] const std::vector<std::uint32_t>& assessing() const { return assessing_; }

 private:
  std::vector<std::uint8_t> codes_;
  std::size_t cells_ = 0, members_ = 0;
  std::vector<std::uint32_t> assessing_;
  std::vector<std::vector<std::uint32_t>> reaching_;  ///< [class][cell]
};

}  // namespace runout::maps
