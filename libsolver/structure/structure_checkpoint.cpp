#include "libsolver/structure/structure_checkpoint.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "libgeom/core/atomic_file.hpp"

namespace gisim::solver {

namespace {

constexpr char kMagic[8] = {'g', 'i', 's', 'i', 'm', 'S', 'T', 'R'};
constexpr std::int64_t kVersion = 2;

}  // namespace

void write_structure_checkpoint(const std::string& path, const geom::Points3& x, const geom::Points3& u,
                                const std::vector<double>& accumulators) {
  if (x.rows() != u.rows()) throw std::invalid_argument("write_structure_checkpoint: x and u need the same rows");
  core::write_atomically(
      path,
      [&](std::ostream& out) {
        const std::int64_t n = x.rows();
        out.write(kMagic, sizeof kMagic);
        out.write(reinterpret_cast<const char*>(&kVersion), sizeof kVersion);
        out.write(reinterpret_cast<const char*>(&n), sizeof n);
        out.write(reinterpret_cast<const char*>(x.data()), static_cast<std::streamsize>(sizeof(double) * 3 * n));
        out.write(reinterpret_cast<const char*>(u.data()), static_cast<std::streamsize>(sizeof(double) * 3 * n));
        const std::int64_t extra = static_cast<std::int64_t>(accumulators.size());
        out.write(reinterpret_cast<const char*>(&extra), sizeof extra);
        out.write(reinterpret_cast<const char*>(accumulators.data()),
                  static_cast<std::streamsize>(sizeof(double) * accumulators.size()));
      },
      core::Durability::Fsync);
}

void read_structure_checkpoint(const std::string& path, Eigen::Index node_count, geom::Points3& x, geom::Points3& u,
                               std::vector<double>* accumulators) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open structure checkpoint");
  char magic[8];
  std::int64_t version = 0, n = 0;
  in.read(magic, sizeof magic);
  in.read(reinterpret_cast<char*>(&version), sizeof version);
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(path + ": not a gisim structure checkpoint");
  if (version != kVersion)
    throw std::runtime_error(path + ": structure checkpoint version " + std::to_string(version) + ", expected " +
                             std::to_string(kVersion));
  if (n != node_count)
    throw std::runtime_error(path + ": structure checkpoint has " + std::to_string(n) + " nodes, the structure has " +
                             std::to_string(node_count));
  x.resize(node_count, 3);
  u.resize(node_count, 3);
  in.read(reinterpret_cast<char*>(x.data()), static_cast<std::streamsize>(sizeof(double) * 3 * n));
  in.read(reinterpret_cast<char*>(u.data()), static_cast<std::streamsize>(sizeof(double) * 3 * n));
  std::int64_t extra = -1;
  in.read(reinterpret_cast<char*>(&extra), sizeof extra);
  if (!in || extra < 0 || extra > 1024) throw std::runtime_error(path + ": structure checkpoint is truncated");
  std::vector<double> values(static_cast<std::size_t>(extra));
  in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(sizeof(double) * values.size()));
  if (!in) throw std::runtime_error(path + ": structure checkpoint is truncated");
  for (double v : values)
    if (!std::isfinite(v)) throw std::runtime_error(path + ": structure checkpoint holds non-finite values");
  if (accumulators) *accumulators = std::move(values);
  if (in.peek() != std::char_traits<char>::eof())
    throw std::runtime_error(path + ": structure checkpoint has trailing bytes");
  if (!x.allFinite() || !u.allFinite())
    throw std::runtime_error(path + ": structure checkpoint holds non-finite values");
}

}  // namespace gisim::solver
