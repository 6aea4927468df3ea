#include "maps/exceedance.hpp"

#include <algorithm>
#include <string>

#include "maps/error.hpp"
#include "maps/rasterise.hpp"

namespace runout::maps {

ExceedanceCounter::ExceedanceCounter(const IntensityRules& rules, std::size_t cells)
    : cells_(cells), assessing_(cells, 0) {
  for (const auto& c : rules.classes) codes_.push_back(c.code);
  std::sort(codes_.begin(), codes_.end());
  reaching_.assign(codes_.size(), std::vector<std::uint32_t>(cells, 0));
}

void ExceedanceCounter::add(const std::vector<std::uint8_t>& classes) {
  if (classes.size() != cells_)
    throw MapError("ensemble member " + std::to_string(members_ + 1) + ": its class raster has " +
                   std::to_string(classes.size()) + " cells, the grid " + std::to_string(cells_));
  for (std::size_t i = 0; i < cells_; ++i) {
    const std::uint8_t c = classes[i];
    if (c == kClassNodata) continue;
    if (c != 0 && !std::binary_search(codes_.begin(), codes_.end(), c))
      throw MapError("ensemble member " + std::to_string(members_ + 1) + ": class code " +
                     std::to_string(c) + " at cell " + std::to_string(i) +
                     " is not a code of the intensity rules");
    ++assessing_[i];
    for (std::size_t k = 0; k < codes_.size(); ++k)
      if (c >= codes_[k]) ++reaching_[k][i];
  }
  ++members_;
}

std::vector<double> ExceedanceCounter::probability(std::size_t k) const {
  std::vector<double> p(cells_, kNodata);
  for (std::size_t i = 0; i < cells_; ++i)
    if (assessing_[i] > 0)
      p[i] = static_cast<double>(reaching_.at(k)[i]) / static_cast<double>(assessing_[i]);
  return p;
}

}  // namespace runout::maps
