#include "libsolver/io/csv_table.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "libgeom/core/atomic_file.hpp"

namespace gisim::solver {

CsvTable::CsvTable(std::string path, std::vector<CsvColumn> columns, std::function<void()> prepare)
    : path_(std::move(path)), columns_(std::move(columns)), prepare_(std::move(prepare)) {}

std::string CsvTable::header() const {
  std::string h;
  for (const CsvColumn& c : columns_) h += (h.empty() ? "" : ",") + c.name;
  return h;
}

void CsvTable::open(bool restart, long restart_step) {
  std::vector<std::string> keep;
  if (restart && std::filesystem::exists(path_)) {
    std::ifstream in(path_, std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    // Only newline-terminated lines are complete rows.
    for (std::size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
      const std::string line = text.substr(start, end - start);
      if (keep.empty()) {
        keep.push_back(line);
        continue;
      }
      std::size_t used = 0;
      long step = 0;
      try {
        step = std::stol(line.substr(0, line.find(',')), &used);
      } catch (const std::exception&) {
        break;
      }
      if (used == 0 || step > restart_step) break;
      keep.push_back(line);
    }
  }
  // Rows under another header would be read by name into the wrong columns: a folder written
  // by a gisim with other columns (or another case) is not continued.
  if (!keep.empty() && keep.front() != header())
    throw std::runtime_error(
        path_ + ": its header (" + std::to_string(std::count(keep.front().begin(), keep.front().end(), ',') + 1) +
        " columns) is not the one this run writes (" + std::to_string(columns_.size()) + " columns: " + header() +
        "): written by another gisim version or case; restart into a "
        "new folder");
  if (keep.empty()) keep.push_back(header());
  core::write_atomically(path_, [&](std::ostream& o) {
    for (const std::string& l : keep) o << l << '\n';
  });
  out_.open(path_, std::ios::app);
  if (!out_) throw std::runtime_error(path_ + ": cannot open for appending");
  out_.precision(10);
}

void CsvTable::write_row() {
  if (prepare_) prepare_();
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) out_ << ',';
    columns_[i].write(out_);
  }
  out_ << '\n';
}

void CsvTable::flush() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace gisim::solver
