#include "libsolver/io/checkpoint.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "libgeom/core/atomic_file.hpp"
#include "libgeom/core/json_reader.hpp"

namespace gisim::solver {

namespace {
// Format 3 added the inside phase's volume target (level_set.volume_correction).
const char kMagic[8] = {'G', 'I', 'S', 'I', 'M', 'C', 'K', '3'};
const char kOlderMagic[8] = {'G', 'I', 'S', 'I', 'M', 'C', 'K', '2'};

struct Header {
  char magic[8];
  std::int32_t n[3];
  double lower[3], h;
  double time;
  std::int64_t step;
  std::int32_t has_previous_velocity;
  double previous_dt;
  double inside_volume_target;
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
  hd.inside_volume_target = s.inside_volume_target;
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
  if (in && std::memcmp(hd.magic, kOlderMagic, 8) == 0)
    throw std::runtime_error(path + ": a checkpoint of format 2, written by an older gisim; this gisim reads format 3");
  if (!in || std::memcmp(hd.magic, kMagic, 8) != 0) throw std::runtime_error(path + ": not a gisim checkpoint");
  for (int d = 0; d < 3; ++d)
    if (hd.n[d] != grid.n[d] || hd.lower[d] != grid.lower[d] || hd.h != grid.h)
      throw std::runtime_error(path + ": checkpoint grid (" + std::to_string(hd.n[0]) + "x" + std::to_string(hd.n[1]) +
                               "x" + std::to_string(hd.n[2]) + ") does not match the case grid");
  if (hd.values_per_field != std::int64_t(grid.size()))
    throw std::runtime_error(path + ": checkpoint field size mismatch");
  if (!std::isfinite(hd.time) || !std::isfinite(hd.previous_dt) || !std::isfinite(hd.inside_volume_target))
    throw std::runtime_error(path + ": checkpoint time, previous time step or volume target is not finite");
  s.time = hd.time;
  s.step = hd.step;
  s.has_previous_velocity = hd.has_previous_velocity != 0;
  s.previous_dt = hd.previous_dt;
  s.inside_volume_target = hd.inside_volume_target;
  // A NaN restored into the state would only surface steps later as a diverged solve.
  auto get = [&](Field& f, const char* name) {
    f.resize(grid.size());
    in.read(reinterpret_cast<char*>(f.data()), std::streamsize(f.size() * sizeof(double)));
    if (!in) throw std::runtime_error(path + ": checkpoint is truncated (in field " + name + ")");
    for (std::size_t i = 0; i < f.size(); ++i)
      if (!std::isfinite(f.data()[i]))
        throw std::runtime_error(path + ": checkpoint field " + name + " value " + std::to_string(i) +
                                 " is not finite (only finite values are allowed)");
  };
  const char* velocity[3] = {"velocity.x", "velocity.y", "velocity.z"};
  const char* previous[3] = {"previous_velocity.x", "previous_velocity.y", "previous_velocity.z"};
  for (int c = 0; c < 3; ++c) get(s.velocity.c[c], velocity[c]);
  for (int c = 0; c < 3; ++c) get(s.previous_velocity.c[c], previous[c]);
  get(s.pressure, "pressure");
  get(s.level_set, "level_set");
  get(s.pressure_increment, "pressure_increment");
  if (in.peek() != std::char_traits<char>::eof())
    throw std::runtime_error(
        path + ": checkpoint has trailing bytes after its last field (a file of another grid or a corrupt copy)");
}

namespace fs = std::filesystem;

std::uint64_t fnv1a64_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::uint64_t h = 0xcbf29ce484222325ULL;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buffer[i]);
      h *= 0x100000001b3ULL;
    }
  }
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return h;
}

std::string checkpoint_part_file(long step, const std::string& name) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%09ld", step);
  return "checkpoint_" + std::string(stamp) + "_" + name + ".bin";
}

std::string CheckpointSet::part_path(const std::string& name) const {
  for (const CheckpointPart& p : parts)
    if (p.name == name) return (fs::path(manifest).parent_path() / p.file).string();
  throw core::InputError(manifest + ": checkpoint set has no part '" + name + "': it belongs to another run");
}

namespace {

std::string hex(std::uint64_t v) {
  char text[24];
  std::snprintf(text, sizeof text, "%016" PRIx64, v);
  return text;
}

bool is_part_file(const std::string& name) {
  return name.size() > 16 && name.compare(0, 11, "checkpoint_") == 0 && name.compare(name.size() - 4, 4, ".bin") == 0;
}

}  // namespace

void commit_checkpoint_set(CheckpointSet& set) {
  const fs::path folder = fs::path(set.manifest).parent_path();
  nlohmann::json parts = nlohmann::json::array();
  for (CheckpointPart& p : set.parts) {
    const std::string path = (folder / p.file).string();
    p.bytes = std::uint64_t(fs::file_size(path));
    p.fnv1a64 = fnv1a64_file(path);
    parts.push_back({{"name", p.name}, {"file", p.file}, {"bytes", p.bytes}, {"fnv1a64", hex(p.fnv1a64)}});
  }
  const nlohmann::json j = {{"format", "gisim-checkpoint"},
                            {"version", CheckpointSet::kVersion},
                            {"step", set.step},
                            {"time_s", set.time},
                            {"parts", parts}};
  core::write_atomically(
      set.manifest, [&](std::ostream& o) { o << j.dump(2) << "\n"; }, core::Durability::Fsync);
  // Only now is the new set the checkpoint: the old one's parts may go.
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (!is_part_file(name)) continue;
    bool current = false;
    for (const CheckpointPart& p : set.parts) current = current || p.file == name;
    std::error_code ignored;
    if (!current) fs::remove(e.path(), ignored);
  }
}

CheckpointSet read_checkpoint_set(const std::string& restart) {
  fs::path manifest(restart);
  std::error_code ec;
  if (fs::is_directory(manifest, ec))
    manifest /= kCheckpointManifest;
  else if (manifest.filename() == "checkpoint.bin")
    manifest = manifest.parent_path() / kCheckpointManifest;
  CheckpointSet set;
  set.manifest = manifest.string();
  const std::string& m = set.manifest;
  if (!fs::exists(manifest, ec))
    throw core::InputError(m + ": " +
                           (ec ? ec.message()
                               : std::string("no checkpoint manifest: --restart takes a run folder or its ") +
                                     kCheckpointManifest +
                                     " (the run wrote no complete checkpoint, or is older than checkpoint sets)"));
  const nlohmann::json j = core::load_json(m);
  auto bad = [&](const std::string& what) { return core::InputError(m + ": " + what); };
  if (!j.is_object() || j.value("format", std::string()) != "gisim-checkpoint")
    throw bad("not a gisim checkpoint manifest (format \"gisim-checkpoint\")");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != CheckpointSet::kVersion)
    throw bad("field 'version' = " + (j.contains("version") ? j["version"].dump() : std::string("(missing)")) +
              ": this gisim reads checkpoint version " + std::to_string(CheckpointSet::kVersion));
  if (!j.contains("step") || !j["step"].is_number_integer() || j["step"].get<long>() < 0)
    throw bad("field 'step': a step number >= 0 is required");
  if (!j.contains("time_s") || !j["time_s"].is_number()) throw bad("field 'time_s': a time in seconds is required");
  if (!j.contains("parts") || !j["parts"].is_array() || j["parts"].empty())
    throw bad("field 'parts': a list of the set's part files is required");
  set.step = j["step"].get<long>();
  set.time = j["time_s"].get<double>();
  for (const nlohmann::json& p : j["parts"]) {
    const bool ok = p.is_object() && p.contains("name") && p["name"].is_string() && p.contains("file") &&
                    p["file"].is_string() && p.contains("bytes") && p["bytes"].is_number_unsigned() &&
                    p.contains("fnv1a64") && p["fnv1a64"].is_string();
    if (!ok) throw bad("field 'parts' = " + p.dump() + ": each part needs name, file, bytes and fnv1a64");
    CheckpointPart part{p["name"].get<std::string>(), p["file"].get<std::string>(), p["bytes"].get<std::uint64_t>(), 0};
    if (part.name.empty() || part.name.find_first_of("/\\") != std::string::npos)
      throw bad("field 'parts' = " + p.dump() + ": a part's name is a plain name, no folder");
    if (part.file != checkpoint_part_file(set.step, part.name))
      throw bad("part '" + part.name + "' is " + part.file + ", not the step " + std::to_string(set.step) + " file " +
                checkpoint_part_file(set.step, part.name) + ": the set mixes steps");
    part.fnv1a64 = std::strtoull(p["fnv1a64"].get<std::string>().c_str(), nullptr, 16);
    const fs::path file = manifest.parent_path() / part.file;
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(file, ec);
    if (ec) throw bad("part '" + part.name + "' (" + part.file + ") is missing: the checkpoint set is incomplete");
    if (size != part.bytes)
      throw bad("part '" + part.name + "' (" + part.file + ") has " + std::to_string(size) +
                " bytes, the manifest says " + std::to_string(part.bytes) +
                ": the checkpoint set is torn or corrupted");
    if (fnv1a64_file(file.string()) != part.fnv1a64)
      throw bad("part '" + part.name + "' (" + part.file + ") fails its checksum (FNV-1a 64 " + hex(part.fnv1a64) +
                "): the checkpoint set is corrupted");
    set.parts.push_back(part);
  }
  return set;
}

}  // namespace gisim::solver
