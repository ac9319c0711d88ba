#include "libsolver/analysis/convergence_study.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "libgeom/core/atomic_file.hpp"

namespace gisim::solver {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// (h1^p - h2^p) / (h2^p - h3^p), increasing in p for h1 > h2 > h3.
double difference_ratio(double p, double h1, double h2, double h3) {
  return (std::pow(h1, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h3, p));
}

}  // namespace

StudyRun study_run(const std::string& label, const PeristalsisReport& report, long cells) {
  StudyRun r;
  r.label = label;
  r.dir = report.dir;
  r.h_m = report.h_m;
  r.cells = cells;
  r.steps = report.cost.total_steps;
  r.wall_per_step_s = report.cost.wall_per_step_s;
  r.overall = to_string(report.overall());
  r.pylorus_resolved = report.pylorus.resolved;
  auto add = [&](std::string key, std::string text, double v) {
    r.values.push_back({std::move(key), std::move(text), v});
  };
  for (const PlaneWave& p : report.travel.planes)
    add("min_relative_area_plane_" + std::to_string(p.plane), "min A/A0, plane " + std::to_string(p.plane),
        p.min_relative_area);
  add("ring_speed_m_s", "ring speed along the centerline [m/s]", report.travel.measured_speed_m_s);
  add("ring_speed_ratio", "ring speed / schedule's", report.travel.speed_ratio);
  add("peak_ring_retrograde_speed_m_s", "peak retrograde mean speed at the ring [m/s]",
      report.jet.peak_retrograde_speed_m_s);
  add("peak_section_retrograde_speed_m_s", "peak retrograde speed through a section [m/s]",
      report.jet.peak_retrograde_min_speed_m_s);
  add("retrograde_time_fraction", "share of the wave with retrograde flow at the ring",
      report.jet.retrograde_time_fraction);
  add("outflow_m3", "outflow through the pylorus by the end [m^3]", report.outflow.outflow_m3);
  add("max_volume_balance_error", "max abs(V - V0 + Q) / max Q", report.outflow.max_balance_error_relative);
  add("ring_flux_error", "max ring-flux balance error (worst plane)", report.ring_flux.max_error_relative);
  add("pylorus_mean_relative_area", "pylorus A/A0 over the hold", report.pylorus.mean_relative_area);
  add("J_deviation_p99_max", "max over time of P99 abs(J - 1)", report.wall.max_J_deviation_p99);
  add("energy_closure_error", "energy budget residual with every term / max W_act",
      report.energy.max_abs_closed_residual_relative);
  const double viscous = report.energy.final_viscous_dissipation_J;
  add("numerical_to_viscous_dissipation", "numerical (advection) / viscous dissipation",
      viscous > 0 ? -report.energy.final_advection_work_J / viscous : NAN);
  return r;
}

std::vector<RichardsonEstimate> richardson(const std::vector<StudyRun>& grids) {
  if (grids.size() != 3) throw std::invalid_argument("richardson: needs three grids");
  const double h1 = grids[0].h_m, h2 = grids[1].h_m, h3 = grids[2].h_m;
  if (!(h1 > h2 && h2 > h3 && h3 > 0)) throw std::invalid_argument("richardson: h must decrease from run to run");
  std::vector<RichardsonEstimate> out;
  for (std::size_t k = 0; k < grids[0].values.size(); ++k) {
    RichardsonEstimate e;
    e.key = grids[0].values[k].key;
    for (const StudyRun& g : grids)
      if (g.values.size() != grids[0].values.size() || g.values[k].key != e.key)
        throw std::invalid_argument("richardson: runs differ in their observations");
    const double f1 = grids[0].values[k].value, f2 = grids[1].values[k].value, f3 = grids[2].values[k].value;
    const double d12 = f1 - f2, d23 = f2 - f3;
    if (std::isfinite(f1) && std::isfinite(f2) && std::isfinite(f3) && d23 != 0 && d12 * d23 > 0) {
      const double target = d12 / d23;
      double lo = 0.1, hi = 6;
      if (target >= difference_ratio(lo, h1, h2, h3) && target <= difference_ratio(hi, h1, h2, h3)) {
        for (int it = 0; it < 100; ++it) {
          const double mid = 0.5 * (lo + hi);
          (difference_ratio(mid, h1, h2, h3) < target ? lo : hi) = mid;
        }
        e.converging = true;
        e.order = 0.5 * (lo + hi);
        e.extrapolated = f3 - d23 / (std::pow(h2 / h3, e.order) - 1);
        e.finest_error = e.extrapolated != 0 ? std::abs(f3 - e.extrapolated) / std::abs(e.extrapolated) : NAN;
      }
    }
    out.push_back(e);
  }
  return out;
}

void write_convergence_study(const std::vector<StudyRun>& grids, const std::vector<StudyRun>& margins,
                             const std::string& out_dir) {
  namespace fs = std::filesystem;
  if (grids.empty()) throw std::invalid_argument("write_convergence_study: no grid runs");
  std::vector<RichardsonEstimate> estimates;
  if (grids.size() == 3) estimates = richardson(grids);

  nlohmann::json j;
  auto run_json = [](const StudyRun& r) {
    nlohmann::json v = nlohmann::json::object();
    for (const StudyValue& s : r.values) v[s.key] = std::isfinite(s.value) ? nlohmann::json(s.value) : nlohmann::json();
    return nlohmann::json{{"label", r.label},     {"dir", r.dir},
                          {"h_m", r.h_m},         {"cells", r.cells},
                          {"steps", r.steps},     {"wall_per_step_s", r.wall_per_step_s},
                          {"overall", r.overall}, {"pylorus_resolved", r.pylorus_resolved},
                          {"values", v}};
  };
  for (const StudyRun& r : grids) j["grids"].push_back(run_json(r));
  for (const StudyRun& r : margins) j["margins"].push_back(run_json(r));
  for (const RichardsonEstimate& e : estimates)
    j["richardson"].push_back({{"key", e.key},
                               {"converging", e.converging},
                               {"order", e.order},
                               {"extrapolated", e.extrapolated},
                               {"finest_relative_error", e.finest_error}});

  core::write_atomically((fs::path(out_dir) / "convergence.json").string(),
                         [&](std::ostream& o) { o << j.dump(2) << '\n'; });

  core::write_atomically((fs::path(out_dir) / "convergence.dat").string(), [&](std::ostream& o) {
    o << "# h_m";
    for (const StudyValue& s : grids[0].values) o << ' ' << s.key;
    o << '\n';
    for (const StudyRun& r : grids) {
      o << r.h_m;
      for (const StudyValue& s : r.values) o << ' ' << (std::isfinite(s.value) ? number(s.value) : "NaN");
      o << '\n';
    }
  });

  core::write_atomically((fs::path(out_dir) / "convergence.md").string(), [&](std::ostream& o) {
    o << "# Example 1: grid convergence and box margin\n\n";
    o << "## Grids\n\n| observation |";
    for (const StudyRun& r : grids) o << ' ' << r.label << " (h = " << number(1e3 * r.h_m) << " mm) |";
    if (!estimates.empty()) o << " order p | extrapolated | finest grid's error |";
    o << "\n|---|";
    for (std::size_t i = 0; i < grids.size() + (estimates.empty() ? 0 : 3); ++i) o << "---|";
    o << '\n';
    for (std::size_t k = 0; k < grids[0].values.size(); ++k) {
      o << "| " << grids[0].values[k].label << " |";
      for (const StudyRun& r : grids) o << ' ' << number(r.values[k].value) << " |";
      if (!estimates.empty()) {
        const RichardsonEstimate& e = estimates[k];
        if (e.converging)
          o << ' ' << number(e.order) << " | " << number(e.extrapolated) << " | " << number(100 * e.finest_error)
            << "% |";
        else
          o << " not monotone | | |";
      }
      o << '\n';
    }
    o << "| fluid cells |";
    for (const StudyRun& r : grids) o << ' ' << r.cells << " |";
    o << "\n| steps; wall time per step [s] |";
    for (const StudyRun& r : grids) o << ' ' << r.steps << "; " << number(r.wall_per_step_s) << " |";
    o << "\n| pylorus resolved (4h < its diameter) |";
    for (const StudyRun& r : grids) o << ' ' << (r.pylorus_resolved ? "yes" : "no") << " |";
    o << "\n| report verdict |";
    for (const StudyRun& r : grids) o << ' ' << r.overall << " |";
    o << "\n\n";
    if (estimates.empty()) o << "Richardson estimates need three grids.\n\n";
    if (margins.empty()) return;
    o << "## Box margin (same grid)\n\n| observation |";
    for (const StudyRun& r : margins) o << ' ' << r.label << " |";
    o << " largest change vs " << margins[0].label << " |\n|---|";
    for (std::size_t i = 0; i <= margins.size(); ++i) o << "---|";
    o << '\n';
    for (std::size_t k = 0; k < margins[0].values.size(); ++k) {
      o << "| " << margins[0].values[k].label << " |";
      double change = 0;
      const double base = margins[0].values[k].value;
      for (const StudyRun& r : margins) {
        o << ' ' << number(r.values[k].value) << " |";
        if (base != 0) change = std::max(change, std::abs(r.values[k].value / base - 1));
      }
      o << ' ' << number(100 * change) << "% |\n";
    }
    o << "| fluid cells |";
    for (const StudyRun& r : margins) o << ' ' << r.cells << " |";
    o << " |\n";
  });
}

}  // namespace gisim::solver
