#pragma once
// Checkpoints. A run's checkpoint is one unit, a set: the fluid's complete FlowState and every
// body's state, each a part file under a step-stamped name ("checkpoint_<step>_<part>.bin"),
// and the manifest "checkpoint.json" (format version, step, time, each part's file, size and
// FNV-1a 64 checksum). The manifest is written last, atomically and fsync'ed, so a crash or a
// full disk at any point leaves the previous set whole; a restart reads the manifest and
// refuses a set whose parts are missing, of another size or checksum, or of another step.
// Bit-exact restart holds on the same machine and thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "libsolver/fluid/flow_solver.hpp"

namespace gisim::solver {

/// Writes the state of a solver on `grid` to `path` (atomically, fsync'ed).
void write_checkpoint(const std::string& path, const Grid& grid, const FlowState& state);

/// Reads `path` into state (sized for grid). Throws std::runtime_error naming the
/// file and the mismatch if it is not a gisim checkpoint of this grid.
void read_checkpoint(const std::string& path, const Grid& grid, FlowState& state);

/// FNV-1a 64 of a file's bytes. Throws std::runtime_error when it cannot be read.
std::uint64_t fnv1a64_file(const std::string& path);

struct CheckpointPart {
  std::string name;  ///< "fluid" or a body's name
  std::string file;  ///< file name beside the manifest
  std::uint64_t bytes = 0, fnv1a64 = 0;
};

/// A checkpoint set as its manifest describes it.
struct CheckpointSet {
  static constexpr int kVersion = 1;
  std::string manifest;  ///< path of checkpoint.json
  long step = 0;
  double time = 0;  ///< [s]
  std::vector<CheckpointPart> parts;

  /// Path of part `name` beside the manifest. Throws core::InputError "MANIFEST: ..." if absent.
  std::string part_path(const std::string& name) const;
};

/// The manifest's name in a run folder.
inline constexpr const char* kCheckpointManifest = "checkpoint.json";

/// The file name of part `name` of the set at `step`: "checkpoint_<step, 9 digits>_<name>.bin".
std::string checkpoint_part_file(long step, const std::string& name);

/// Completes `set` (its parts written beside set.manifest: sizes and checksums measured here)
/// and replaces the manifest atomically with fsync. Then removes every other
/// "checkpoint_*.bin" in the folder: the previous set's parts and any set a crash left
/// without a manifest.
void commit_checkpoint_set(CheckpointSet& set);

/// The manifest a restart names: a run folder, its checkpoint.json, or its checkpoint.bin
/// (read as the folder's manifest). Reads it and verifies every part (present, size,
/// checksum). Throws core::InputError with a one-line "PATH: ..." message for a missing,
/// malformed, incomplete or corrupted set.
CheckpointSet read_checkpoint_set(const std::string& restart);

}  // namespace gisim::solver
