#pragma once
// The colour map of each field, shared by our pictures and the ParaView states, so a field
// looks the same in both: lambda as in the gnuplot wall pictures (contracted dark red, relaxed
// pale blue), ratios and signed fields diverging about the middle, speeds and densities
// sequential from pale to dark (legible on white paper and in grey print).
#include <array>
#include <string>
#include <vector>

namespace gisim::solver::render {

struct ColourStop {
  double at;                  ///< 0..1 along the colour range
  std::array<double, 3> rgb;  ///< 0..1
};

/// The stops of `field`'s map on `layer` ("wall", "interface", "slice"), at 0 and 1 included,
/// increasing; interpolated in RGB.
std::vector<ColourStop> colour_map(const std::string& layer, const std::string& field);

}  // namespace gisim::solver::render
