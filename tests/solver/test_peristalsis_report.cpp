// The peristalsis report on synthetic run folders with known answers: area dips at each
// Gaussian plane's t_avg plus a chosen lag, a ring velocity with a known retrograde peak, a
// cavity that loses exactly (or 5 % more than) its outflow, an inverted element, and broken
// files whose errors must name the culprit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "libsolver/activation/activation_schedule.hpp"
#include "libsolver/analysis/peristalsis_report.hpp"

using namespace gisim;
using namespace gisim::solver;
namespace fs = std::filesystem;

namespace {

const ActivationSchedule& table2() {
  static const ActivationSchedule s = ActivationSchedule::load(std::string(GISIM_DATA_DIR) + "/activation_table2.json");
  return s;
}

constexpr double kDt = 0.005;         // row spacing [s]
constexpr int kRows = 721;            // t = 0 .. 3.6 s
constexpr double kDipWidth = 0.15;    // e-folding half width of the area dips [s]
constexpr double kV0 = 2e-4;          // initial cavity volume [m^3]
constexpr double kOutflowEnd = 5e-6;  // cumulative outflow at t = 3.6 s [m^3]

/// What a synthetic run looks like; defaults give a run that passes every observation.
struct Synthetic {
  double lag_s = 0.05;                 ///< every Gaussian plane's area minimum at t_avg + lag
  std::map<int, double> plane_lag_s;   ///< per-plane overrides of lag_s
  std::map<int, double> plane_depth;   ///< per-plane overrides of the dip depth r_max
  double volume_loss_per_outflow = 1;  ///< cavity loses this times the outflow
  int inverted_row = -1;               ///< row with 2 inverted elements and det F = -0.1
  std::string omit_column;             ///< left out of diagnostics.csv
  std::string bad_min_J;               ///< text written as min_J in row 10
  int section_rows = kRows;            ///< fewer: sections.csv lags behind (a running solver)
  bool run_summary = false;
};

double row_time(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", k * kDt);
  return std::stod(buf);
}

double t_avg(int plane) { return 1.25 + 0.25 * (plane - 4); }  // Table 2, planes 4..11
double r_max(int plane) { return std::min(0.2 + 0.1 * (plane - 4), 0.5); }

double dip(const Synthetic& s, int plane, double t) {
  const auto it = s.plane_lag_s.find(plane);
  const double c = t_avg(plane) + (it == s.plane_lag_s.end() ? s.lag_s : it->second);
  return std::exp(-std::pow((t - c) / kDipWidth, 2));
}

/// The run folders this process wrote, removed when it exits.
struct TempDirs {
  std::vector<fs::path> dirs;
  ~TempDirs() {
    for (const auto& d : dirs) fs::remove_all(d);
  }
};
TempDirs temp_dirs;

/// Writes a run folder under the system temp dir and returns its path.
std::string write_run(const std::string& name, const Synthetic& s) {
  const fs::path dir = fs::temp_directory_path() / ("gisim_peristalsis_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  temp_dirs.dirs.push_back(dir);
  fs::create_directories(dir);

  const std::vector<std::string> diag_names = {"step",
                                               "t_s",
                                               "dt_s",
                                               "kinetic_energy_J",
                                               "max_speed_m_s",
                                               "wall_s",
                                               "cavity_volume_m3",
                                               "outflow_rate_m3_s",
                                               "outflow_m3",
                                               "structure_kinetic_energy_J",
                                               "elastic_energy_J",
                                               "structure_max_speed_m_s",
                                               "min_J",
                                               "inverted_elements",
                                               "interaction_points"};
  std::ofstream diag(dir / "diagnostics.csv");
  diag.precision(17);
  for (std::size_t c = 0; c < diag_names.size(); ++c)
    if (diag_names[c] != s.omit_column) diag << (c ? "," : "") << diag_names[c];
  diag << "\n";
  for (int k = 0; k < kRows; ++k) {
    const double t = row_time(k), q = kOutflowEnd * t / 3.6;
    const bool inverted = k == s.inverted_row;
    std::ostringstream min_J;
    min_J.precision(17);
    if (k == 10 && !s.bad_min_J.empty())
      min_J << s.bad_min_J;
    else
      min_J << (inverted ? -0.1 : 1 - 0.3 * dip(s, 8, t));
    std::map<std::string, std::string> v;
    const auto put = [&](const std::string& n, double x) {
      std::ostringstream o;
      o.precision(17);
      o << x;
      v[n] = o.str();
    };
    put("step", k);
    v["t_s"] = std::to_string(t);
    put("dt_s", kDt);
    put("kinetic_energy_J", 2e-6 * t);
    put("max_speed_m_s", 0.1);
    put("wall_s", 5 + 0.1 * k);
    put("cavity_volume_m3", kV0 - s.volume_loss_per_outflow * q);
    put("outflow_rate_m3_s", kOutflowEnd / 3.6);
    put("outflow_m3", q);
    put("structure_kinetic_energy_J", 1e-6);
    put("elastic_energy_J", 1e-5 * (1 + t));
    put("structure_max_speed_m_s", 0.01);
    v["min_J"] = min_J.str();
    put("inverted_elements", inverted ? 2 : 0);
    put("interaction_points", 1000);
    bool first = true;
    for (const auto& n : diag_names)
      if (n != s.omit_column) {
        diag << (first ? "" : ",") << v[n];
        first = false;
      }
    diag << "\n";
  }

  // Planes 3 (inactive) and 12 (the held pylorus) are not part of the wave: their stronger
  // contraction and faster jet must not be taken for the ring's.
  std::ofstream sec(dir / "sections.csv");
  sec.precision(17);
  sec << "step,t_s";
  for (int p = 3; p <= 12; ++p)
    for (const char* q : {"area_%d_m2", "axial_mean_%d_m_s", "axial_min_%d_m_s", "axial_max_%d_m_s"}) {
      char buf[64];
      std::snprintf(buf, sizeof buf, q, p);
      sec << "," << buf;
    }
  sec << "\n";
  for (int k = 0; k < s.section_rows; ++k) {
    const double t = row_time(k);
    sec << k << "," << t;
    for (int p = 3; p <= 12; ++p) {
      const double a0 = 1e-3 * (1 + 0.1 * p);
      double area = a0, mean = -1.0, min = -1.5;
      if (p == 12) {
        area = a0 * (1 - 0.7 * std::min(t, 1.0));
      } else if (p >= 4) {
        area = a0 * (1 - (s.plane_depth.count(p) ? s.plane_depth.at(p) : r_max(p)) * dip(s, p, t));
        // Retrograde (-0.02 m/s) at every Gaussian plane for t in [1.5, 3.0] s, forward
        // (+0.01 m/s) otherwise; plane 8 adds a 0.05 m/s retrograde peak at its dip.
        mean = (k >= 300 && k <= 600 ? -0.02 : 0.01) - (p == 8 ? 0.05 * dip(s, 8, t) : 0);
        // The section's most retrograde point: 0.01 m/s beyond the mean, and a 0.2 m/s spike
        // at plane 10 in row 240 (t = 1.2 s), where the ring is elsewhere.
        min = mean - 0.01 - (p == 10 && k == 240 ? 0.2 : 0);
      }
      sec << "," << area << "," << mean << "," << min << "," << mean + 0.01;
    }
    sec << "\n";
  }
  if (s.run_summary) {
    std::ofstream(dir / "run_summary.json") << R"({"steps": 720, "final_time_s": 3.6, "wall_s": 120, "setup_s": 20,
      "threads": 2, "peak_rss_bytes": 1073741824, "cells": 262144, "structure_nodes": 5000,
      "structure_elements": 20000, "new_field": 1,
      "seconds": {"structure_forces": 40, "coupling": 30, "fluid": 25, "output": 5}})";
  }
  return dir.string();
}

PeristalsisReport report_of(const std::string& name, const Synthetic& s) {
  return compute_peristalsis_report(read_peristalsis_run(write_run(name, s)), table2());
}

std::string read_error(const std::string& name, const Synthetic& s) {
  try {
    read_peristalsis_run(write_run(name, s));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PeristalsisReport, ContractionTravelsInStepWithTheSchedule) {
  const PeristalsisReport rep = report_of("travel", {});
  const auto& tr = rep.travel;
  ASSERT_EQ(tr.planes.size(), 8u);  // the Gaussian planes 4..11, not 3 or 12
  for (std::size_t i = 0; i < tr.planes.size(); ++i) {
    const int plane = static_cast<int>(4 + i);
    EXPECT_EQ(tr.planes[i].plane, plane);
    EXPECT_NEAR(tr.planes[i].t_avg_s, t_avg(plane), 1e-12);
    EXPECT_NEAR(tr.planes[i].t_min_area_s, t_avg(plane) + 0.05, 1e-9);
    EXPECT_NEAR(tr.planes[i].lag_s, 0.05, 1e-9);
    EXPECT_NEAR(tr.planes[i].min_relative_area, 1 - r_max(plane), 1e-12);
  }
  EXPECT_TRUE(tr.times_increasing);
  EXPECT_NEAR(tr.max_abs_lag_s, 0.05, 1e-9);
  EXPECT_TRUE(tr.pass);
  // The ring moves 4, 5, ..., 11, once each; plane 12's deeper constriction is not the ring.
  ASSERT_EQ(tr.ring.size(), 8u);
  for (std::size_t i = 0; i < tr.ring.size(); ++i) EXPECT_EQ(tr.ring[i].plane, static_cast<int>(4 + i));
  EXPECT_NEAR(tr.ring.front().t_start_s, 0, 1e-12);
  EXPECT_NEAR(tr.ring.back().t_end_s, 3.6, 1e-9);
  EXPECT_TRUE(rep.pass());
}

TEST(PeristalsisReport, LateMinimumFailsTheTravelCheck) {
  Synthetic s;
  s.plane_lag_s[6] = 0.25;  // at t = 2.0 s, still after plane 5 (1.55 s), before plane 7 (2.05 s)
  const auto& tr = report_of("late", s).travel;
  EXPECT_TRUE(tr.times_increasing);
  EXPECT_NEAR(tr.max_abs_lag_s, 0.25, 1e-9);
  EXPECT_FALSE(tr.pass);

  s.plane_lag_s[6] = 0.35;  // at 2.1 s, after plane 7's minimum: out of order
  EXPECT_FALSE(report_of("order", s).travel.times_increasing);
}

TEST(PeristalsisReport, PlanesTooWeakToTimeAreReportedNotJudged) {
  Synthetic s;
  s.plane_depth[4] = 0.02;  // narrows 2%: below the 5% needed to time its minimum
  s.plane_lag_s[4] = -0.4;  // and its flat minimum lies far from t_avg
  const auto& tr = report_of("weak", s).travel;
  ASSERT_EQ(tr.planes.front().plane, 4);
  EXPECT_FALSE(tr.planes.front().timed);
  EXPECT_EQ(tr.timed_planes, 7);
  EXPECT_NEAR(tr.max_abs_lag_s, 0.05, 1e-9);  // the timed planes' lag only
  EXPECT_TRUE(tr.pass);

  s.plane_depth[4] = 0.06;  // deep enough to be timed: its 0.4 s lag fails the check
  EXPECT_FALSE(report_of("weak_timed", s).travel.pass);
}

TEST(PeristalsisReport, RetrogradeJetAtTheRing) {
  const auto& jet = report_of("jet", {}).jet;
  EXPECT_NEAR(jet.peak_retrograde_speed_m_s, 0.07, 1e-12);
  EXPECT_NEAR(jet.peak_retrograde_time_s, 2.30, 1e-9);
  EXPECT_EQ(jet.peak_retrograde_plane, 8);
  EXPECT_NEAR(jet.peak_retrograde_min_speed_m_s, 0.2, 1e-12);  // 0.01 - 0.01 - 0.2 at plane 10
  EXPECT_NEAR(jet.peak_retrograde_min_time_s, 1.2, 1e-9);
  EXPECT_EQ(jet.peak_retrograde_min_plane, 10);
  EXPECT_NEAR(jet.wave_start_s, 1.0, 1e-12);
  EXPECT_NEAR(jet.wave_end_s, 3.25, 1e-12);
  EXPECT_EQ(jet.wave_rows, 451);                                   // t = 1.0 .. 3.25 s
  EXPECT_NEAR(jet.retrograde_row_fraction, 301.0 / 451.0, 1e-12);  // t = 1.5 .. 3.0 s
  EXPECT_TRUE(jet.pass);
}

TEST(PeristalsisReport, VolumeBalanceHoldsAndLeakFails) {
  const auto& ok = report_of("balance", {}).outflow;
  EXPECT_NEAR(ok.initial_volume_m3, kV0, 1e-18);
  EXPECT_NEAR(ok.outflow_m3, kOutflowEnd, 1e-18);
  EXPECT_NEAR(ok.outflow_fraction, 0.025, 1e-12);
  EXPECT_NEAR(ok.volume_change_m3, -kOutflowEnd, 1e-18);
  EXPECT_LT(ok.balance_error_relative, 1e-9);
  EXPECT_TRUE(ok.pass);

  // The cavity loses outflow / 0.95: |dV + Q| / |dV| = 1 - 0.95.
  Synthetic s;
  s.volume_loss_per_outflow = 1 / 0.95;
  const auto& leak = report_of("leak", s).outflow;
  EXPECT_NEAR(leak.balance_error_relative, 0.05, 1e-9);
  EXPECT_NEAR(leak.balance_error_m3, kOutflowEnd * (1 / 0.95 - 1), 1e-15);
  EXPECT_NEAR(leak.balance_error_relative_to_initial_volume, kOutflowEnd * (1 / 0.95 - 1) / kV0, 1e-12);
  EXPECT_FALSE(leak.pass);
}

TEST(PeristalsisReport, PhysicalChecksAndInvertedElement) {
  const auto& ok = report_of("physical", {}).physical;
  EXPECT_TRUE(ok.all_finite);
  EXPECT_EQ(ok.rows_with_inverted_elements, 0);
  EXPECT_NEAR(ok.min_det_F, 0.7, 1e-12);
  EXPECT_NEAR(ok.min_det_F_time_s, 2.30, 1e-9);
  const double e_end = 1e-5 * 4.6 + 1e-6 + 2e-6 * 3.6;  // elastic + structure KE + fluid KE at 3.6 s
  EXPECT_NEAR(ok.max_total_energy_J, e_end, 1e-18);
  EXPECT_NEAR(ok.max_total_energy_time_s, 3.6, 1e-9);
  EXPECT_NEAR(ok.final_total_energy_J, e_end, 1e-18);
  EXPECT_TRUE(ok.pass);

  Synthetic s;
  s.inverted_row = 400;
  const PeristalsisReport bad = report_of("inverted", s);
  EXPECT_EQ(bad.physical.rows_with_inverted_elements, 1);
  EXPECT_EQ(bad.physical.max_inverted_elements, 2);
  EXPECT_NEAR(bad.physical.min_det_F, -0.1, 1e-12);
  EXPECT_FALSE(bad.physical.pass);
  EXPECT_FALSE(bad.pass());

  // Columns built in memory can hold what the reader rejects.
  PeristalsisRun run = read_peristalsis_run(write_run("nan", {}));
  run.elastic_energy_J[100] = std::nan("");
  const auto& nan = compute_peristalsis_report(run, table2()).physical;
  EXPECT_FALSE(nan.all_finite);
  EXPECT_TRUE(std::isnan(nan.max_total_energy_J));
  EXPECT_FALSE(nan.pass);
}

TEST(PeristalsisReport, CostFromSummaryOrDiagnostics) {
  const auto& csv = report_of("cost_csv", {}).cost;
  EXPECT_FALSE(csv.from_run_summary);
  EXPECT_EQ(csv.steps, 720);
  EXPECT_NEAR(csv.wall_s, 77, 1e-9);
  EXPECT_NEAR(csv.wall_per_step_s, 0.1, 1e-12);

  Synthetic s;
  s.run_summary = true;
  const auto& sum = report_of("cost_json", s).cost;
  EXPECT_TRUE(sum.from_run_summary);
  EXPECT_EQ(sum.steps, 720);
  EXPECT_NEAR(sum.wall_s, 120, 1e-12);
  EXPECT_NEAR(sum.wall_per_step_s, 100.0 / 720, 1e-12);
  ASSERT_TRUE(sum.summary);
  EXPECT_EQ(sum.summary->structure_elements, 20000);
  EXPECT_NEAR(sum.summary->coupling_s, 30, 1e-12);
}

TEST(PeristalsisReport, UnfinishedRunKeepsTheCommonRows) {
  Synthetic s;
  s.section_rows = 500;
  const PeristalsisRun run = read_peristalsis_run(write_run("running", s));
  EXPECT_EQ(run.t_s.size(), 500u);
  EXPECT_EQ(run.sections.front().area_m2.size(), 500u);
}

TEST(PeristalsisReport, BrokenFilesNameTheCulprit) {
  Synthetic missing;
  missing.omit_column = "min_J";
  const std::string e1 = read_error("missing", missing);
  EXPECT_NE(e1.find("diagnostics.csv: no column \"min_J\""), std::string::npos) << e1;

  Synthetic text;
  text.bad_min_J = "abc";  // row 10 is line 12: the header, then row 0 on line 2
  const std::string e2 = read_error("text", text);
  EXPECT_NE(e2.find("diagnostics.csv: line 12, column \"min_J\": \"abc\" is not a number"), std::string::npos) << e2;

  Synthetic inf;
  inf.bad_min_J = "inf";
  const std::string e3 = read_error("inf", inf);
  EXPECT_NE(e3.find("line 12, column \"min_J\": \"inf\" is not finite"), std::string::npos) << e3;
  EXPECT_EQ(e3.find('\n'), std::string::npos);
}

TEST(PeristalsisReport, SummaryFilesCarryTheNumbers) {
  Synthetic s;
  s.run_summary = true;
  const std::string dir = write_run("summary", s);
  write_peristalsis_summary(compute_peristalsis_report(read_peristalsis_run(dir), table2()), dir);
  EXPECT_FALSE(fs::exists(fs::path(dir) / "summary.json.tmp"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "summary.md.tmp"));

  std::ifstream in(fs::path(dir) / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j.at("pass").get<bool>());
  EXPECT_EQ(j.at("contraction_travels").at("planes").size(), 8u);
  EXPECT_NEAR(j.at("contraction_travels").at("planes")[4].at("t_min_area_s").get<double>(), 2.30, 1e-9);
  EXPECT_NEAR(j.at("retrograde_jet").at("peak_retrograde_speed_m_s").get<double>(), 0.07, 1e-12);
  EXPECT_NEAR(j.at("pylorus_open").at("outflow_m3").get<double>(), kOutflowEnd, 1e-18);
  EXPECT_NEAR(j.at("nothing_unphysical").at("min_det_F").get<double>(), 0.7, 1e-12);
  EXPECT_EQ(j.at("cost").at("source").get<std::string>(), "run_summary.json");
  EXPECT_NEAR(j.at("cost").at("share_of_stepping").at("structure_forces").get<double>(), 0.4, 1e-12);

  std::ifstream md_in(fs::path(dir) / "summary.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("## 1. The contraction travels: **PASS**"), std::string::npos) << md;
  EXPECT_NE(md.find("## 3. The pylorus is not fully closed: **PASS**"), std::string::npos);
}
