#include "libsolver/analysis/peristalsis_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "libgeom/core/json_reader.hpp"
#include "libsolver/io/diagnostics_columns.hpp"

namespace gisim::solver {

namespace {

namespace fs = std::filesystem;

/// A CSV file as columns looked up by header name; a column is parsed as numbers when asked
/// for, so text columns the report does not use (e.g. dt_limit) are no error.
class CsvColumns {
 public:
  explicit CsvColumns(const std::string& path) : path_(path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open file");
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file (no header row)");
    names_ = split(line);
    columns_.resize(names_.size());
    for (std::size_t line_no = 2; std::getline(in, line); ++line_no) {
      if (line.empty() || line == "\r") continue;
      const std::vector<std::string> fields = split(line);
      // A last line without its newline is one a running solver is still writing.
      if (in.eof() && fields.size() < names_.size()) break;
      if (fields.size() != names_.size())
        throw std::runtime_error(path + ": line " + std::to_string(line_no) + " has " + std::to_string(fields.size()) +
                                 " fields, the header has " + std::to_string(names_.size()));
      for (std::size_t c = 0; c < fields.size(); ++c) columns_[c].push_back(fields[c]);
      line_numbers_.push_back(line_no);
    }
  }

  bool has(const std::string& name) const { return std::find(names_.begin(), names_.end(), name) != names_.end(); }
  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }

  /// The column's first `rows` values; throws naming the file and the column if it is absent.
  std::vector<double> column(const std::string& name, std::size_t rows) const {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end()) throw std::runtime_error(path_ + ": no column \"" + name + "\" in the header");
    const std::vector<std::string>& text = columns_[static_cast<std::size_t>(it - names_.begin())];
    std::vector<double> v(rows);
    for (std::size_t r = 0; r < rows; ++r) v[r] = parse(text[r], line_numbers_[r], name);
    return v;
  }

 private:
  static std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
  }
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) out.push_back(trim(f));
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
  }
  double parse(const std::string& text, std::size_t line_no, const std::string& name) const {
    const std::string where = path_ + ": line " + std::to_string(line_no) + ", column \"" + name + "\": ";
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size())
      throw std::runtime_error(where + "\"" + text + "\" is not a number");
    if (!std::isfinite(x)) throw std::runtime_error(where + "\"" + text + "\" is not finite");
    return x;
  }

  std::string path_;
  std::vector<std::string> names_;
  std::vector<std::vector<std::string>> columns_;
  std::vector<std::size_t> line_numbers_;
};

RunSummaryRecord read_run_summary(const std::string& path) {
  const nlohmann::json root_json = core::load_json(path);
  // Not strict about unknown keys: the solver may add fields without breaking the report.
  core::JsonReader root(root_json, path);
  constexpr double kBig = 1e18;
  RunSummaryRecord s;
  s.steps = static_cast<long>(root.number("steps", core::between(0, kBig, "")));
  s.final_time_s = root.number("final_time_s", core::between(0, kBig, "s"));
  s.wall_s = root.number("wall_s", core::between(0, kBig, "s"));
  s.setup_s = root.number("setup_s", core::between(0, kBig, "s"));
  s.threads = static_cast<int>(root.number("threads", core::between(0, 1e6, "")));
  s.peak_rss_bytes = root.number("peak_rss_bytes", core::between(0, kBig, "bytes"));
  s.cells = static_cast<long>(root.number("cells", core::between(0, kBig, "")));
  s.structure_nodes = static_cast<long>(root.number("structure_nodes", core::between(0, kBig, "")));
  s.structure_elements = static_cast<long>(root.number("structure_elements", core::between(0, kBig, "")));
  core::JsonReader sec = root.object("seconds");
  s.structure_forces_s = sec.number("structure_forces", core::between(0, kBig, "s"));
  s.coupling_s = sec.number("coupling", core::between(0, kBig, "s"));
  s.fluid_s = sec.number("fluid", core::between(0, kBig, "s"));
  s.output_s = sec.number("output", core::between(0, kBig, "s"));
  return s;
}

/// The section planes of a sections.csv header: the i of every area_<i>_m2, increasing.
std::vector<int> section_planes(const CsvColumns& csv) {
  std::vector<int> planes;
  for (const std::string& n : csv.names()) {
    const std::string pre = columns::section_area_prefix, post = columns::section_area_suffix;
    if (n.size() <= pre.size() + post.size() || n.compare(0, pre.size(), pre) != 0 ||
        n.compare(n.size() - post.size(), post.size(), post) != 0)
      continue;
    const std::string digits = n.substr(pre.size(), n.size() - pre.size() - post.size());
    if (digits.find_first_not_of("0123456789") == std::string::npos) planes.push_back(std::stoi(digits));
  }
  std::sort(planes.begin(), planes.end());
  return planes;
}

}  // namespace

PeristalsisRun read_peristalsis_run(const std::string& dir) {
  const std::string diag_path = (fs::path(dir) / "diagnostics.csv").string();
  const std::string sec_path = (fs::path(dir) / "sections.csv").string();
  const CsvColumns diag(diag_path), sec(sec_path);
  const std::size_t n = std::min(diag.rows(), sec.rows());

  PeristalsisRun run;
  run.dir = dir;
  run.step = diag.column(columns::step.name, n);
  run.t_s = diag.column(columns::time.name, n);
  run.wall_s = diag.column(columns::wall.name, n);
  run.kinetic_energy_J = diag.column(columns::kinetic_energy.name, n);
  run.viscous_power_W = diag.column(columns::viscous_power.name, n);
  if (diag.has(columns::advection_power.name) && diag.has(columns::projection_energy_loss.name)) {
    run.advection_power_W = diag.column(columns::advection_power.name, n);
    run.projection_energy_loss_J = diag.column(columns::projection_energy_loss.name, n);
  }
  run.cavity_volume_m3 = diag.column(columns::cavity_volume.name, n);
  run.outflow_rate_m3_s = diag.column(columns::outflow_rate.name, n);
  run.outflow_m3 = diag.column(columns::outflow.name, n);
  run.structure_kinetic_energy_J = diag.column(columns::structure_kinetic_energy.name, n);
  run.elastic_energy_J = diag.column(columns::elastic_energy.name, n);
  run.activation_power_W = diag.column(columns::activation_power.name, n);
  run.min_J = diag.column(columns::min_J.name, n);
  run.J_deviation_p01 = diag.column(columns::J_deviation_p01.name, n);
  run.J_deviation_p50 = diag.column(columns::J_deviation_p50.name, n);
  run.J_deviation_p99 = diag.column(columns::J_deviation_p99.name, n);
  run.inverted_elements = diag.column(columns::inverted_elements.name, n);

  const std::vector<double> sec_step = sec.column(columns::step.name, n);
  for (std::size_t r = 0; r < n; ++r)
    if (sec_step[r] != run.step[r]) {
      std::ostringstream s;
      s << sec_path << ": data row " << r + 1 << " has step " << sec_step[r] << " where diagnostics.csv has step "
        << run.step[r];
      throw std::runtime_error(s.str());
    }
  for (int plane : section_planes(sec)) {
    SectionSeries s;
    s.plane = plane;
    s.area_m2 = sec.column(columns::section_area(plane), n);
    s.axial_mean_m_s = sec.column(columns::section_axial_mean(plane), n);
    s.axial_min_m_s = sec.column(columns::section_axial_min(plane), n);
    s.axial_max_m_s = sec.column(columns::section_axial_max(plane), n);
    if (sec.has(columns::section_distal_volume(plane)))
      s.distal_volume_m3 = sec.column(columns::section_distal_volume(plane), n);
    run.sections.push_back(std::move(s));
  }
  const fs::path summary = fs::path(dir) / "run_summary.json";
  if (fs::exists(summary)) run.summary = read_run_summary(summary.string());
  return run;
}

}  // namespace gisim::solver
