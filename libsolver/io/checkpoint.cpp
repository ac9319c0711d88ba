#include "libsolver/io/checkpoint.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "libgeom/core/atomic_file.hpp"

namespace gisim::solver {

namespace {
const char kMagic[8] = {'G', 'I', 'S', 'I', 'M', 'C', 'K', '2'};

struct Header {
  char magic[8];
  std::int32_t n[3];
  double lower[3], h;
  double time;
  std::int64_t step;
  std::int32_t has_previous_velocity;
  double previous_dt;
  std::int64_t values_per_field;
};
}  // namespace

void write_checkpoint(const std::string& path, const Grid& grid, const FlowState& s) {
  Header hd{};
  std::memcpy(hd.magic, kMagic, 8);
  for (int d = 0; d < 3; ++d) {
    hd.n[d] = grid.n[d];
    hd.lower[d] = grid.lower[d];
  }
  hd.h = grid.h;
  hd.time = s.time;
  hd.step = s.step;
  hd.has_previous_velocity = s.has_previous_velocity;
  hd.previous_dt = s.previous_dt;
  hd.values_per_field = std::int64_t(grid.size());
  core::write_atomically(
      path,
      [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(&hd), sizeof hd);
        auto put = [&](const Field& f) {
          out.write(reinterpret_cast<const char*>(f.data()), std::streamsize(f.size() * sizeof(double)));
        };
        for (int c = 0; c < 3; ++c) put(s.velocity.c[c]);
        for (int c = 0; c < 3; ++c) put(s.previous_velocity.c[c]);
        put(s.pressure);
        put(s.level_set);
        put(s.pressure_increment);
      },
      core::Durability::Fsync);
}

void read_checkpoint(const std::string& path, const Grid& grid, FlowState& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open checkpoint");
  Header hd{};
  in.read(reinterpret_cast<char*>(&hd), sizeof hd);
  if (!in || std::memcmp(hd.magic, kMagic, 8) != 0) throw std::runtime_error(path + ": not a gisim checkpoint");
  for (int d = 0; d < 3; ++d)
    if (hd.n[d] != grid.n[d] || hd.lower[d] != grid.lower[d] || hd.h != grid.h)
      throw std::runtime_error(path + ": checkpoint grid (" + std::to_string(hd.n[0]) + "x" + std::to_string(hd.n[1]) +
                               "x" + std::to_string(hd.n[2]) + ") does not match the case grid");
  if (hd.values_per_field != std::int64_t(grid.size()))
    throw std::runtime_error(path + ": checkpoint field size mismatch");
  s.time = hd.time;
  s.step = hd.step;
  s.has_previous_velocity = hd.has_previous_velocity != 0;
  s.previous_dt = hd.previous_dt;
  auto get = [&](Field& f) {
    f.resize(grid.size());
    in.read(reinterpret_cast<char*>(f.data()), std::streamsize(f.size() * sizeof(double)));
  };
  for (int c = 0; c < 3; ++c) get(s.velocity.c[c]);
  for (int c = 0; c < 3; ++c) get(s.previous_velocity.c[c]);
  get(s.pressure);
  get(s.level_set);
  get(s.pressure_increment);
  if (!in) throw std::runtime_error(path + ": checkpoint is truncated");
}

}  // namespace gisim::solver
