#include "libsolver/render/colour_maps.hpp"

namespace gisim::solver::render {
namespace {

std::array<double, 3> hex(unsigned v) {
  return {((v >> 16) & 255) / 255.0, ((v >> 8) & 255) / 255.0, (v & 255) / 255.0};
}

}  // namespace

std::vector<ColourStop> colour_map(const std::string& layer, const std::string& field) {
  if (field == "lambda")
    return {
        {0.0, hex(0x67001f)}, {0.3, hex(0xb2182b)}, {0.6, hex(0xef8a62)}, {0.84, hex(0xfddbc7)}, {1.0, hex(0xd1e5f0)}};
  if (field == "J" || field == "fiber_stretch" || field == "pressure" || field == "level_set")
    return {
        {0.0, hex(0x2166ac)}, {0.25, hex(0x67a9cf)}, {0.5, hex(0xf7f7f7)}, {0.75, hex(0xef8a62)}, {1.0, hex(0xb2182b)}};
  if (field == "density") return {{0.0, hex(0xdeebf7)}, {0.5, hex(0x6baed6)}, {1.0, hex(0x08306b)}};
  if (layer == "interface")
    return {
        {0.0, hex(0x2c7bb6)}, {0.25, hex(0xabd9e9)}, {0.5, hex(0xffffbf)}, {0.75, hex(0xfdae61)}, {1.0, hex(0xd7191c)}};
  return {
      {0.0, hex(0xffffcc)}, {0.25, hex(0xa1dab4)}, {0.5, hex(0x41b6c4)}, {0.75, hex(0x2c7fb8)}, {1.0, hex(0x253494)}};
}

}  // namespace gisim::solver::render
