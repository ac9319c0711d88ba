#pragma once
// The one write path for every output file: write under a temporary name unique to this
// process, flush, close, check every error, optionally fsync, then rename into place. A
// failed or interrupted write never leaves a file under its final name; a reader sees the
// old file or the whole new one.

#include <functional>
#include <ostream>
#include <string>

namespace gisim::core {

enum class Durability {
  Rename,  ///< atomic rename only (outputs that can be regenerated)
  Fsync,   ///< also fsync the file and its folder before and after the rename (checkpoints)
};

/// Writes `path` through `write`, which fills the stream. Throws std::runtime_error naming
/// `path` and the system error if any write, flush, close, fsync or rename fails; the
/// temporary file is removed then.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                      Durability durability = Durability::Rename);

/// The same for writers that open the file themselves by name (VTK, Gmsh, assimp): `write`
/// is called with the temporary path and must create it completely or throw. The file's
/// size is checked to be non-zero after the write.
void write_file_atomically(const std::string& path, const std::function<void(const std::string& temporary)>& write,
                           Durability durability = Durability::Rename);

/// The temporary name write_atomically uses for `path`: "<path>.tmp-<pid>".
std::string temporary_path(const std::string& path);

}  // namespace gisim::core
