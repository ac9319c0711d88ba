#include "libsolver/analysis/peristalsis_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "libgeom/core/atomic_file.hpp"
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
  run.cavity_volume_m3 = diag.column(columns::cavity_volume.name, n);
  run.outflow_m3 = diag.column(columns::outflow.name, n);
  run.structure_kinetic_energy_J = diag.column(columns::structure_kinetic_energy.name, n);
  run.elastic_energy_J = diag.column(columns::elastic_energy.name, n);
  run.min_J = diag.column(columns::min_J.name, n);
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
    run.sections.push_back(std::move(s));
  }
  const fs::path summary = fs::path(dir) / "run_summary.json";
  if (fs::exists(summary)) run.summary = read_run_summary(summary.string());
  return run;
}

PeristalsisReport compute_peristalsis_report(const PeristalsisRun& run, const ActivationSchedule& schedule,
                                             const ReportTolerances& tol) {
  const std::size_t n = run.t_s.size();
  std::vector<const std::vector<double>*> columns = {&run.step,
                                                     &run.t_s,
                                                     &run.wall_s,
                                                     &run.kinetic_energy_J,
                                                     &run.cavity_volume_m3,
                                                     &run.outflow_m3,
                                                     &run.structure_kinetic_energy_J,
                                                     &run.elastic_energy_J,
                                                     &run.min_J,
                                                     &run.inverted_elements};
  for (const auto& s : run.sections)
    for (const auto* c : {&s.area_m2, &s.axial_mean_m_s, &s.axial_min_m_s, &s.axial_max_m_s}) columns.push_back(c);
  if (n == 0) throw std::invalid_argument("peristalsis report: the run has no rows");
  for (const auto* c : columns)
    if (c->size() != n) throw std::invalid_argument("peristalsis report: columns of different lengths");

  // The wave: the Gaussian planes the run has sections of, by plane index (= fundus to pylorus).
  std::vector<const PlaneActivation*> wave;
  std::vector<const SectionSeries*> wave_sections;
  for (const auto& s : run.sections)
    for (const auto& p : schedule.planes())
      if (p.plane == s.plane && p.law == ActivationLaw::Gaussian) {
        wave.push_back(&p);
        wave_sections.push_back(&s);
      }
  if (wave.empty())
    throw std::runtime_error(run.dir + "/sections.csv: none of its planes is Gaussian-activated in the schedule");
  std::vector<std::vector<double>> relative(wave.size(), std::vector<double>(n));
  for (std::size_t w = 0; w < wave.size(); ++w) {
    const std::vector<double>& a = wave_sections[w]->area_m2;
    if (!(a[0] > 0))
      throw std::runtime_error(run.dir + "/sections.csv: area_" + std::to_string(wave[w]->plane) +
                               "_m2 is not positive in the first row");
    for (std::size_t r = 0; r < n; ++r) relative[w][r] = a[r] / a[0];
  }

  PeristalsisReport rep;
  rep.dir = run.dir;
  rep.rows = static_cast<long>(n);
  rep.final_time_s = run.t_s.back();

  // 1. The contraction travels.
  TravelObservation& tr = rep.travel;
  tr.lag_tolerance_s = tol.lag_s;
  tr.min_contraction = tol.min_contraction;
  tr.times_increasing = true;
  double last_timed = -HUGE_VAL;
  for (std::size_t w = 0; w < wave.size(); ++w) {
    const auto r =
        static_cast<std::size_t>(std::min_element(relative[w].begin(), relative[w].end()) - relative[w].begin());
    PlaneWave pw;
    pw.plane = wave[w]->plane;
    pw.t_avg_s = 0.5 * (wave[w]->t_a + wave[w]->t_b);
    pw.t_min_area_s = run.t_s[r];
    pw.lag_s = pw.t_min_area_s - pw.t_avg_s;
    pw.min_relative_area = relative[w][r];
    pw.timed = 1 - pw.min_relative_area >= tol.min_contraction;
    if (pw.timed) {
      if (!(pw.t_min_area_s > last_timed)) tr.times_increasing = false;
      last_timed = pw.t_min_area_s;
      tr.max_abs_lag_s = std::max(tr.max_abs_lag_s, std::abs(pw.lag_s));
      ++tr.timed_planes;
    }
    tr.planes.push_back(pw);
  }
  // Two timed planes at least: one plane's minimum shows a contraction, not that it travels.
  tr.pass = tr.timed_planes >= 2 && tr.times_increasing && tr.max_abs_lag_s < tol.lag_s;

  std::vector<std::size_t> ring(n);  // index into wave of the contracting ring, per row
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t w = 1; w < wave.size(); ++w)
      if (relative[w][r] < relative[ring[r]][r]) ring[r] = w;
    if (tr.ring.empty() || tr.ring.back().plane != wave[ring[r]]->plane)
      tr.ring.push_back({wave[ring[r]]->plane, run.t_s[r], run.t_s[r]});
    tr.ring.back().t_end_s = run.t_s[r];
  }

  // 2. The retrograde jet (retrograde = negative axial velocity, toward the fundus).
  JetObservation& jet = rep.jet;
  jet.peak_retrograde_speed_m_s = -std::numeric_limits<double>::infinity();
  jet.peak_retrograde_min_speed_m_s = -std::numeric_limits<double>::infinity();
  jet.wave_start_s = std::numeric_limits<double>::infinity();
  jet.wave_end_s = -std::numeric_limits<double>::infinity();
  for (const auto* p : wave) {
    jet.wave_start_s = std::min(jet.wave_start_s, p->t_a);
    jet.wave_end_s = std::max(jet.wave_end_s, p->t_b);
  }
  long retrograde_rows = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const double ring_mean = wave_sections[ring[r]]->axial_mean_m_s[r];
    if (-ring_mean > jet.peak_retrograde_speed_m_s) {
      jet.peak_retrograde_speed_m_s = -ring_mean;
      jet.peak_retrograde_time_s = run.t_s[r];
      jet.peak_retrograde_plane = wave[ring[r]]->plane;
    }
    for (std::size_t w = 0; w < wave.size(); ++w)
      if (-wave_sections[w]->axial_min_m_s[r] > jet.peak_retrograde_min_speed_m_s) {
        jet.peak_retrograde_min_speed_m_s = -wave_sections[w]->axial_min_m_s[r];
        jet.peak_retrograde_min_time_s = run.t_s[r];
        jet.peak_retrograde_min_plane = wave[w]->plane;
      }
    if (run.t_s[r] >= jet.wave_start_s && run.t_s[r] <= jet.wave_end_s) {
      ++jet.wave_rows;
      if (ring_mean < 0) ++retrograde_rows;
    }
  }
  jet.retrograde_row_fraction = jet.wave_rows > 0 ? static_cast<double>(retrograde_rows) / jet.wave_rows : 0;
  jet.pass = jet.peak_retrograde_speed_m_s > 0;

  // 3. The pylorus is not fully closed: what leaves the cavity is what it loses.
  OutflowObservation& out = rep.outflow;
  out.initial_volume_m3 = run.cavity_volume_m3.front();
  out.final_volume_m3 = run.cavity_volume_m3.back();
  out.volume_change_m3 = out.final_volume_m3 - out.initial_volume_m3;
  out.outflow_m3 = run.outflow_m3.back();
  out.outflow_fraction = out.outflow_m3 / out.initial_volume_m3;
  out.balance_error_m3 = std::abs(out.volume_change_m3 + out.outflow_m3);
  const double scale = std::max(std::abs(out.volume_change_m3), std::abs(out.outflow_m3));
  out.balance_error_relative = scale > 0 ? out.balance_error_m3 / scale : 0;
  out.balance_error_relative_to_initial_volume = out.balance_error_m3 / out.initial_volume_m3;
  out.balance_tolerance = tol.volume_balance;
  out.pass = out.outflow_m3 > 0 && out.balance_error_relative <= tol.volume_balance;

  // 4. Nothing unphysical.
  PhysicalObservation& ph = rep.physical;
  ph.all_finite = true;
  for (const auto* c : columns)
    for (double x : *c) ph.all_finite = ph.all_finite && std::isfinite(x);
  ph.min_det_F = std::numeric_limits<double>::infinity();
  ph.max_total_energy_J = -std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < n; ++r) {
    if (run.inverted_elements[r] > 0) ++ph.rows_with_inverted_elements;
    ph.max_inverted_elements = std::max(ph.max_inverted_elements, run.inverted_elements[r]);
    if (run.min_J[r] < ph.min_det_F) {
      ph.min_det_F = run.min_J[r];
      ph.min_det_F_time_s = run.t_s[r];
    }
    const double e = run.elastic_energy_J[r] + run.structure_kinetic_energy_J[r] + run.kinetic_energy_J[r];
    // A NaN energy is kept as the maximum so that the finiteness check below fails on it.
    if (e > ph.max_total_energy_J || std::isnan(e)) {
      ph.max_total_energy_J = e;
      ph.max_total_energy_time_s = run.t_s[r];
    }
    if (r + 1 == n) ph.final_total_energy_J = e;
  }
  ph.pass =
      ph.all_finite && ph.rows_with_inverted_elements == 0 && ph.min_det_F > 0 && std::isfinite(ph.max_total_energy_J);

  // Cost.
  CostReport& cost = rep.cost;
  cost.summary = run.summary;
  cost.from_run_summary = run.summary.has_value();
  if (run.summary) {
    cost.steps = run.summary->steps;
    cost.wall_s = run.summary->wall_s;
    cost.wall_per_step_s = cost.steps > 0 ? (run.summary->wall_s - run.summary->setup_s) / cost.steps : 0;
  } else {
    // Row 0's wall_s is the setup; the steps are the rows after it.
    cost.steps = static_cast<long>(run.step.back() - run.step.front());
    cost.wall_s = run.wall_s.back();
    cost.wall_per_step_s = cost.steps > 0 ? (run.wall_s.back() - run.wall_s.front()) / cost.steps : 0;
  }
  return rep;
}

namespace {

std::string num(double x, const char* format = "%.4g") {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

const char* verdict(bool pass) { return pass ? "**PASS**" : "**FAIL**"; }

/// A JSON number, or null where it is not finite (JSON has no NaN or infinity).
nlohmann::json jnum(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json summary_json(const PeristalsisReport& rep) {
  using nlohmann::json;
  json planes = json::array(), ring = json::array();
  for (const auto& p : rep.travel.planes)
    planes.push_back({{"plane", p.plane},
                      {"t_avg_s", p.t_avg_s},
                      {"t_min_area_s", p.t_min_area_s},
                      {"lag_s", p.lag_s},
                      {"min_relative_area", jnum(p.min_relative_area)},
                      {"timed", p.timed}});
  for (const auto& r : rep.travel.ring)
    ring.push_back({{"plane", r.plane}, {"t_start_s", r.t_start_s}, {"t_end_s", r.t_end_s}});
  const auto& jet = rep.jet;
  const auto& out = rep.outflow;
  const auto& ph = rep.physical;
  json cost = {{"source", rep.cost.from_run_summary ? "run_summary.json" : "diagnostics.csv"},
               {"steps", rep.cost.steps},
               {"wall_s", rep.cost.wall_s},
               {"wall_per_step_s", rep.cost.wall_per_step_s}};
  if (const auto& s = rep.cost.summary) {
    const double stepping = s->wall_s - s->setup_s;
    const auto share = [&](double x) { return jnum(stepping > 0 ? x / stepping : 0); };
    cost.update({{"final_time_s", s->final_time_s},
                 {"setup_s", s->setup_s},
                 {"threads", s->threads},
                 {"peak_rss_bytes", s->peak_rss_bytes},
                 {"cells", s->cells},
                 {"structure_nodes", s->structure_nodes},
                 {"structure_elements", s->structure_elements},
                 {"seconds",
                  {{"structure_forces_s", s->structure_forces_s},
                   {"coupling_s", s->coupling_s},
                   {"fluid_s", s->fluid_s},
                   {"output_s", s->output_s}}},
                 {"share_of_stepping",
                  {{"structure_forces", share(s->structure_forces_s)},
                   {"coupling", share(s->coupling_s)},
                   {"fluid", share(s->fluid_s)},
                   {"output", share(s->output_s)}}}});
  }
  return {
      {"run_dir", rep.dir},
      {"rows", rep.rows},
      {"final_time_s", rep.final_time_s},
      {"pass", rep.pass()},
      {"contraction_travels",
       {{"pass", rep.travel.pass},
        {"times_increasing", rep.travel.times_increasing},
        {"max_abs_lag_s", rep.travel.max_abs_lag_s},
        {"min_contraction", rep.travel.min_contraction},
        {"timed_planes", rep.travel.timed_planes},
        {"lag_tolerance_s", rep.travel.lag_tolerance_s},
        {"planes", planes},
        {"ring", ring}}},
      {"retrograde_jet",
       {{"pass", jet.pass},
        {"peak_retrograde_speed_m_s", jnum(jet.peak_retrograde_speed_m_s)},
        {"peak_retrograde_time_s", jet.peak_retrograde_time_s},
        {"peak_retrograde_plane", jet.peak_retrograde_plane},
        {"peak_retrograde_min_speed_m_s", jnum(jet.peak_retrograde_min_speed_m_s)},
        {"peak_retrograde_min_time_s", jet.peak_retrograde_min_time_s},
        {"peak_retrograde_min_plane", jet.peak_retrograde_min_plane},
        {"wave_start_s", jet.wave_start_s},
        {"wave_end_s", jet.wave_end_s},
        {"wave_rows", jet.wave_rows},
        {"retrograde_row_fraction", jet.retrograde_row_fraction}}},
      {"pylorus_open",
       {{"pass", out.pass},
        {"initial_volume_m3", jnum(out.initial_volume_m3)},
        {"final_volume_m3", jnum(out.final_volume_m3)},
        {"volume_change_m3", jnum(out.volume_change_m3)},
        {"outflow_m3", jnum(out.outflow_m3)},
        {"outflow_fraction_of_initial_volume", jnum(out.outflow_fraction)},
        {"balance_error_m3", jnum(out.balance_error_m3)},
        {"balance_error_relative", jnum(out.balance_error_relative)},
        {"balance_error_relative_to_initial_volume", jnum(out.balance_error_relative_to_initial_volume)},
        {"balance_tolerance", out.balance_tolerance}}},
      {"nothing_unphysical",
       {{"pass", ph.pass},
        {"all_finite", ph.all_finite},
        {"rows_with_inverted_elements", ph.rows_with_inverted_elements},
        {"max_inverted_elements", jnum(ph.max_inverted_elements)},
        {"min_det_F", jnum(ph.min_det_F)},
        {"min_det_F_time_s", ph.min_det_F_time_s},
        {"max_total_energy_J", jnum(ph.max_total_energy_J)},
        {"max_total_energy_time_s", ph.max_total_energy_time_s},
        {"final_total_energy_J", jnum(ph.final_total_energy_J)}}},
      {"cost", cost},
  };
}

std::string summary_markdown(const PeristalsisReport& rep) {
  std::ostringstream md;
  md << "# Gastric peristalsis (Example 1): observations\n\n"
     << "Run folder: `" << rep.dir << "`, " << rep.rows << " rows, t = 0 .. " << num(rep.final_time_s) << " s. "
     << "Overall: " << verdict(rep.pass()) << "\n\n";

  const auto& tr = rep.travel;
  md << "## 1. The contraction travels: " << verdict(tr.pass) << "\n\n"
     << "Minimum of the relative lumen area A(t)/A(0) per Gaussian-activated plane; pass: times strictly "
        "increasing toward the pylorus and every |lag| < "
     << num(tr.lag_tolerance_s) << " s over the planes that narrow by at least " << num(100 * tr.min_contraction)
     << "% (" << tr.timed_planes << " timed; times increasing: " << (tr.times_increasing ? "yes" : "no")
     << ", max |lag| " << num(tr.max_abs_lag_s) << " s).\n\n"
     << "| plane | t_avg [s] | time of min area [s] | lag [s] | min A/A0 | timed |\n|---|---|---|---|---|---|\n";
  for (const auto& p : tr.planes)
    md << "| " << p.plane << " | " << num(p.t_avg_s) << " | " << num(p.t_min_area_s) << " | " << num(p.lag_s) << " | "
       << num(p.min_relative_area) << " | " << (p.timed ? "yes" : "no (too weak)") << " |\n";
  md << "\nContracting ring (Gaussian plane of smallest A/A0):\n\n| plane | from t [s] | to t [s] |\n|---|---|---|\n";
  for (const auto& r : tr.ring) md << "| " << r.plane << " | " << num(r.t_start_s) << " | " << num(r.t_end_s) << " |\n";

  const auto& jet = rep.jet;
  md << "\n## 2. The retrograde jet: " << verdict(jet.pass) << "\n\n"
     << "Axial velocity is along the fundus-to-pylorus normal; retrograde speed = -axial. Pass: the peak "
        "retrograde mean speed at the ring is positive.\n\n"
     << "| quantity | value | t [s] | plane |\n|---|---|---|---|\n"
     << "| peak retrograde mean speed at the ring [m/s] | " << num(jet.peak_retrograde_speed_m_s) << " | "
     << num(jet.peak_retrograde_time_s) << " | " << jet.peak_retrograde_plane << " |\n"
     << "| peak of -axial_min over Gaussian planes [m/s] | " << num(jet.peak_retrograde_min_speed_m_s) << " | "
     << num(jet.peak_retrograde_min_time_s) << " | " << jet.peak_retrograde_min_plane << " |\n"
     << "| rows with retrograde ring mean during the wave (t = " << num(jet.wave_start_s) << " .. "
     << num(jet.wave_end_s) << " s, " << jet.wave_rows << " rows) | " << num(jet.retrograde_row_fraction, "%.3f")
     << " | | |\n";

  const auto& out = rep.outflow;
  md << "\n## 3. The pylorus is not fully closed: " << verdict(out.pass) << "\n\n"
     << "Pass: outflow > 0 and |dV + outflow| / max(|dV|, outflow) <= " << num(out.balance_tolerance) << ".\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| initial cavity volume V0 [m^3] | " << num(out.initial_volume_m3) << " |\n"
     << "| final cavity volume [m^3] | " << num(out.final_volume_m3) << " |\n"
     << "| volume change dV [m^3] | " << num(out.volume_change_m3) << " |\n"
     << "| cumulative outflow [m^3] | " << num(out.outflow_m3) << " |\n"
     << "| outflow / V0 | " << num(out.outflow_fraction) << " |\n"
     << "| balance error abs(dV + outflow) [m^3] | " << num(out.balance_error_m3) << " |\n"
     << "| balance error / max(abs(dV), outflow) | " << num(out.balance_error_relative) << " |\n"
     << "| balance error / V0 | " << num(out.balance_error_relative_to_initial_volume) << " |\n";

  const auto& ph = rep.physical;
  md << "\n## 4. Nothing unphysical: " << verdict(ph.pass) << "\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| all values finite | " << (ph.all_finite ? "yes" : "no") << " |\n"
     << "| rows with inverted elements | " << ph.rows_with_inverted_elements << " (max "
     << num(ph.max_inverted_elements) << " elements) |\n"
     << "| min det F | " << num(ph.min_det_F) << " at t = " << num(ph.min_det_F_time_s) << " s |\n"
     << "| max total energy (elastic + structure KE + fluid KE) [J] | " << num(ph.max_total_energy_J)
     << " at t = " << num(ph.max_total_energy_time_s) << " s |\n"
     << "| final total energy [J] | " << num(ph.final_total_energy_J) << " |\n";

  const auto& c = rep.cost;
  md << "\n## Cost\n\nFrom " << (c.from_run_summary ? "run_summary.json" : "diagnostics.csv (run unfinished)")
     << ".\n\n| quantity | value |\n|---|---|\n"
     << "| steps | " << c.steps << " |\n| wall time [s] | " << num(c.wall_s) << " |\n"
     << "| wall time per step, setup excluded [s] | " << num(c.wall_per_step_s) << " |\n";
  if (const auto& s = c.summary) {
    const double stepping = s->wall_s - s->setup_s;
    const auto part = [&](const char* name, double x) {
      md << "| " << name << " [s] (share of stepping) | " << num(x) << " ("
         << num(stepping > 0 ? 100 * x / stepping : 0, "%.1f") << " %) |\n";
    };
    md << "| setup [s] | " << num(s->setup_s) << " |\n| threads | " << s->threads << " |\n"
       << "| peak memory [MiB] | " << num(s->peak_rss_bytes / (1024.0 * 1024.0), "%.1f") << " |\n"
       << "| fluid cells | " << s->cells << " |\n| structure nodes / elements | " << s->structure_nodes << " / "
       << s->structure_elements << " |\n";
    part("structure forces", s->structure_forces_s);
    part("coupling", s->coupling_s);
    part("fluid", s->fluid_s);
    part("output", s->output_s);
  }
  return md.str();
}

void write_text(const fs::path& path, const std::string& text) {
  core::write_atomically(path.string(), [&](std::ostream& o) { o << text; });
}

}  // namespace

void write_peristalsis_summary(const PeristalsisReport& report, const std::string& out_dir) {
  write_text(fs::path(out_dir) / "summary.md", summary_markdown(report));
  write_text(fs::path(out_dir) / "summary.json", summary_json(report).dump(2) + "\n");
}

}  // namespace gisim::solver
