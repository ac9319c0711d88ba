#pragma once
// A per-step CSV file with declared columns (name, unit, getter). A fresh run writes the
// header; a restart keeps the header and the complete rows up to the restart step (a partial
// last row of a killed run is dropped), then rows are appended as the run goes.
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "libsolver/io/diagnostics_columns.hpp"

namespace gisim::solver {

struct CsvColumn {
  std::string name;                          ///< header text
  std::string unit;                          ///< see columns::Name
  std::function<void(std::ostream&)> write;  ///< writes the current value
};

inline CsvColumn csv_column(const columns::Name& n, std::function<void(std::ostream&)> write) {
  return {n.name, n.unit, std::move(write)};
}

class CsvTable {
 public:
  /// `prepare` (optional) runs before each row's getters (a measurement they share).
  CsvTable(std::string path, std::vector<CsvColumn> columns, std::function<void()> prepare = {});

  const std::string& path() const { return path_; }
  const std::vector<CsvColumn>& columns() const { return columns_; }
  std::string header() const;

  /// Fresh: writes the header. Restart (the file exists): keeps the rows whose first field
  /// is <= restart_step; a missing file on restart starts fresh; a file whose header differs
  /// from this table's throws std::runtime_error naming it. Atomic either way.
  void open(bool restart, long restart_step);
  void write_row();
  /// Flushes the stream; throws std::runtime_error naming the file if a write failed.
  void flush();

 private:
  std::string path_;
  std::vector<CsvColumn> columns_;
  std::function<void()> prepare_;
  std::ofstream out_;
};

}  // namespace gisim::solver
