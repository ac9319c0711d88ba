// The peristalsis report on synthetic run folders with known answers. The default synthetic
// run is a correct one (every observation passes): area dips at each Gaussian plane's t_avg
// plus a lag, planes 2 cm apart (ring speed 8 cm/s), a ring flow retrograde most of the wave,
// a pylorus held at 70% of its area whose section flux is the outflow, a cavity that loses
// exactly its outflow, and an energy budget with 10% numerical dissipation. Each wrong run
// (sign-flipped outflow, a wall that does not move, a jet the wrong way, a leak, a doubled
// activation power, a wave the wrong way or at the wrong speed, |J - 1| too large, a pylorus
// that does not close like the static wall) must fail its check; and broken files must name
// the culprit.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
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

constexpr double kDt = 0.005;             // row spacing [s]
constexpr int kRows = 801;                // t = 0 .. 4 s
constexpr double kDipWidth = 0.15;        // e-folding half width of the area dips [s]
constexpr double kV0 = 2e-4;              // initial cavity volume [m^3]
constexpr double kOutflowRate = 1e-6;     // outflow through the open end [m^3/s]
constexpr double kSpacing = 0.02;         // distance between neighbouring plane origins [m]
constexpr double kPylorusHeld = 0.7;      // A/A0 of plane 12 from t = 1 s
constexpr double kActivationPeak = 1e-3;  // activation power amplitude [W]

/// What a synthetic run looks like; defaults give a run that passes every observation.
struct Synthetic {
  double lag_s = 0.05;                 ///< every Gaussian plane's area minimum at t_avg + lag
  std::map<int, double> plane_lag_s;   ///< per-plane overrides of lag_s
  std::map<int, double> plane_depth;   ///< per-plane overrides of the dip depth r_max
  bool frozen_wall = false;            ///< every area stays at its row-0 value
  double jet_sign = 1;                 ///< -1: the Gaussian planes' axial velocities reversed
  double outflow_sign = 1;             ///< -1: outflow (cumulative and rate) sign-flipped
  double volume_loss_per_outflow = 1;  ///< cavity loses this times the outflow
  bool leak = false;                   ///< the cavity loses volume, nothing leaves
  double activation_factor = 1;        ///< activation power written this times the true one
  double J_p99_factor = 1;             ///< P99 of |det F - 1| this times the default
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

double area0(int plane) { return 1e-3 * (1 + 0.1 * plane); }

/// Plane 12: smoothstep from A0 to kPylorusHeld A0 over 0 .. 1 s, then held.
double pylorus_area(double t) {
  const double x = std::min(t, 1.0);
  return area0(12) * (1 - (1 - kPylorusHeld) * (3 * x * x - 2 * x * x * x));
}

/// Activation power P(t) = P0 sin(pi t / 4): W_act = 4 P0 / pi (1 - cos(pi t / 4)), the
/// viscous term dissipates 30% of it and the scheme 10%, so E - E0 = 0.6 W_act.
double activation_power(double t) { return kActivationPeak * std::sin(M_PI * t / 4); }
double activation_work(double t) { return 4 * kActivationPeak / M_PI * (1 - std::cos(M_PI * t / 4)); }

/// The run folders this process wrote, removed when it exits.
struct TempDirs {
  std::vector<fs::path> dirs;
  ~TempDirs() {
    for (const auto& d : dirs) fs::remove_all(d);
  }
};
TempDirs temp_dirs;

std::string text(double x) {
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}

/// Writes a run folder under the system temp dir and returns its path.
std::string write_run(const std::string& name, const Synthetic& s) {
  const fs::path dir = fs::temp_directory_path() / ("gisim_peristalsis_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  temp_dirs.dirs.push_back(dir);
  fs::create_directories(dir);

  const std::vector<std::string> diag_names = {"step",
                                               "advection_power_W",
                                               "projection_energy_loss_J",
                                               "t_s",
                                               "dt_s",
                                               "kinetic_energy_J",
                                               "viscous_power_W",
                                               "max_speed_m_s",
                                               "wall_s",
                                               "cavity_volume_m3",
                                               "outflow_rate_m3_s",
                                               "outflow_m3",
                                               "structure_kinetic_energy_J",
                                               "elastic_energy_J",
                                               "structure_max_speed_m_s",
                                               "activation_power_W",
                                               "min_J",
                                               "J_deviation_p01",
                                               "J_deviation_p50",
                                               "J_deviation_p99",
                                               "inverted_elements",
                                               "interaction_points"};
  std::ofstream diag(dir / "diagnostics.csv");
  for (std::size_t c = 0; c < diag_names.size(); ++c)
    if (diag_names[c] != s.omit_column) diag << (c ? "," : "") << diag_names[c];
  diag << "\n";
  for (int k = 0; k < kRows; ++k) {
    const double t = row_time(k), q = kOutflowRate * t;
    const bool inverted = k == s.inverted_row;
    const double energy = 0.6 * activation_work(t);
    std::map<std::string, std::string> v;
    v["step"] = std::to_string(k);
    v["t_s"] = std::to_string(t);
    v["dt_s"] = text(kDt);
    v["kinetic_energy_J"] = text(0.25 * energy);
    v["viscous_power_W"] = text(-0.3 * activation_power(t));
    v["advection_power_W"] = text(-0.1 * activation_power(t));  // the scheme's 10%
    v["projection_energy_loss_J"] = "0";
    v["max_speed_m_s"] = "0.1";
    v["wall_s"] = text(5 + 0.1 * k);
    v["cavity_volume_m3"] = text(kV0 - s.volume_loss_per_outflow * q);
    v["outflow_rate_m3_s"] = text(s.leak ? 0 : s.outflow_sign * kOutflowRate);
    v["outflow_m3"] = text(s.leak ? 0 : s.outflow_sign * q);
    v["structure_kinetic_energy_J"] = text(0.05 * energy);
    v["elastic_energy_J"] = text(0.75 * energy);
    v["structure_max_speed_m_s"] = "0.01";
    v["activation_power_W"] = text(s.activation_factor * activation_power(t));
    v["min_J"] = k == 10 && !s.bad_min_J.empty() ? s.bad_min_J : text(inverted ? -0.1 : 1 - 0.3 * dip(s, 8, t));
    v["J_deviation_p01"] = "1e-4";
    v["J_deviation_p50"] = "5e-3";
    v["J_deviation_p99"] = text(s.J_p99_factor * 0.05 * (1 + dip(s, 8, t)));
    v["inverted_elements"] = inverted ? "2" : "0";
    v["interaction_points"] = "1000";
    bool first = true;
    for (const auto& n : diag_names)
      if (n != s.omit_column) {
        diag << (first ? "" : ",") << v.at(n);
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
    for (const char* q :
         {"area_%d_m2", "axial_mean_%d_m_s", "axial_min_%d_m_s", "axial_max_%d_m_s", "distal_volume_%d_m3"}) {
      char buf[64];
      std::snprintf(buf, sizeof buf, q, p);
      sec << "," << buf;
    }
  sec << "\n";
  // The cavity beyond plane p fills with the true flux through p less the outflow
  // (dV/dt = Q_p - Q_out, the trapezoid rule on the rows, as the report integrates).
  std::map<int, double> distal, last_net;
  for (int k = 0; k < s.section_rows; ++k) {
    const double t = row_time(k);
    sec << k << "," << t;
    for (int p = 3; p <= 12; ++p) {
      const double a0 = area0(p);
      double area = a0, mean = -1.0, min = -1.5;
      if (p == 12) {
        area = s.frozen_wall ? a0 : pylorus_area(t);
        // The flux through the pyloric section is what leaves through the open end.
        mean = (s.leak ? 0 : kOutflowRate) / area;
        min = mean - 0.01;
      } else if (p >= 4) {
        if (!s.frozen_wall) area = a0 * (1 - (s.plane_depth.count(p) ? s.plane_depth.at(p) : r_max(p)) * dip(s, p, t));
        // Retrograde (-0.02 m/s) at every Gaussian plane for t in [1.5, 3.0] s, forward
        // (+0.01 m/s) otherwise; plane 8 adds a 0.05 m/s retrograde peak at its dip.
        mean = s.jet_sign * ((k >= 300 && k <= 600 ? -0.02 : 0.01) - (p == 8 ? 0.05 * dip(s, 8, t) : 0));
        // The section's most retrograde point: 0.01 m/s beyond the mean, and a 0.2 m/s spike
        // at plane 10 in row 240 (t = 1.2 s), where the ring is elsewhere.
        min = mean - 0.01 - (p == 10 && k == 240 ? 0.2 : 0);
      }
      const double true_mean = p >= 4 && p <= 11 ? mean / s.jet_sign : mean;
      const double net = true_mean * area - (s.leak ? 0 : kOutflowRate);
      distal[p] = k == 0 ? 1e-4 * (13 - p) : distal[p] + 0.5 * kDt * (net + last_net[p]);
      last_net[p] = net;
      sec << "," << area << "," << mean << "," << min << "," << mean + 0.01 << "," << distal[p];
    }
    sec << "\n";
  }
  if (s.run_summary) {
    std::ofstream(dir / "run_summary.json") << R"({"steps": 800, "final_time_s": 4.0, "wall_s": 120, "setup_s": 20,
      "threads": 2, "peak_rss_bytes": 1073741824, "cells": 262144, "structure_nodes": 5000,
      "structure_elements": 20000, "new_field": 1,
      "seconds": {"structure_forces": 40, "coupling": 30, "fluid": 25, "output": 5}})";
  }
  return dir.string();
}

/// Table 2, h = 2 mm (kernel 8 mm, well inside the 5.3 cm pylorus), 14 planes 2 cm apart
/// along x, and a static pylorus reference at 68% of the rest area.
ReportSetup setup() {
  ReportSetup s;
  s.schedule = table2();
  s.h_m = 2e-3;
  s.kernel_width_cells = 4;
  for (int p = 1; p <= 14; ++p)
    s.planes.push_back({p, Eigen::Vector3d(kSpacing * (p - 1), 0, 0), Eigen::Vector3d::UnitX()});
  s.pylorus_reference = SectionAreaReference{area0(12), 0.68 * area0(12), 4.0};
  return s;
}

PeristalsisReport report_of(const std::string& name, const Synthetic& s, const ReportSetup& su = setup()) {
  return compute_peristalsis_report(read_peristalsis_run(write_run(name, s)), su);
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

TEST(PeristalsisReport, CorrectRunPassesEveryObservation) {
  const PeristalsisReport rep = report_of("correct", {});
  for (const auto& [name, v, why] : std::vector<std::tuple<std::string, Verdict, std::string>>{
           {"travel", rep.travel.verdict, rep.travel.reason},
           {"jet", rep.jet.verdict, rep.jet.reason},
           {"ring flux", rep.ring_flux.verdict, rep.ring_flux.reason},
           {"flux", rep.flux.verdict, rep.flux.reason},
           {"pylorus", rep.pylorus.verdict, rep.pylorus.reason},
           {"outflow", rep.outflow.verdict, rep.outflow.reason},
           {"wall", rep.wall.verdict, rep.wall.reason},
           {"energy", rep.energy.verdict, rep.energy.reason},
           {"physical", rep.physical.verdict, rep.physical.reason}})
    EXPECT_EQ(v, Verdict::Pass) << name << ": " << why;
  EXPECT_EQ(rep.overall(), Verdict::Pass);
}

TEST(PeristalsisReport, ContractionTravelsInStepAndAtTheScheduleSpeed) {
  const PeristalsisReport rep = report_of("travel", {});
  const auto& tr = rep.travel;
  ASSERT_EQ(tr.planes.size(), 8u);  // the Gaussian planes 4..11, not 3 or 12
  for (std::size_t i = 0; i < tr.planes.size(); ++i) {
    const int plane = static_cast<int>(4 + i);
    EXPECT_EQ(tr.planes[i].plane, plane);
    EXPECT_NEAR(tr.planes[i].position_m, kSpacing * (plane - 1), 1e-15);
    EXPECT_NEAR(tr.planes[i].t_avg_s, t_avg(plane), 1e-12);
    EXPECT_NEAR(tr.planes[i].t_min_area_s, t_avg(plane) + 0.05, 1e-9);
    EXPECT_NEAR(tr.planes[i].lag_s, 0.05, 1e-9);
    EXPECT_NEAR(tr.planes[i].min_relative_area, 1 - r_max(plane), 1e-12);
  }
  EXPECT_TRUE(tr.times_increasing);
  EXPECT_NEAR(tr.max_abs_lag_s, 0.05, 1e-9);
  // 2 cm every 0.25 s; a constant lag leaves the speed unchanged.
  EXPECT_NEAR(tr.schedule_speed_m_s, 0.08, 1e-12);
  EXPECT_NEAR(tr.measured_speed_m_s, 0.08, 1e-9);
  EXPECT_NEAR(tr.speed_ratio, 1, 1e-9);
  EXPECT_EQ(tr.verdict, Verdict::Pass) << tr.reason;
  // During the wave the ring moves 4, 5, ..., 11, once each; plane 12's deeper constriction
  // is not the ring.
  ASSERT_EQ(tr.ring.size(), 8u);
  for (std::size_t i = 0; i < tr.ring.size(); ++i) EXPECT_EQ(tr.ring[i].plane, static_cast<int>(4 + i));
  EXPECT_NEAR(tr.ring.front().t_start_s, 1.0, 1e-12);  // the wave's window only
  EXPECT_NEAR(tr.ring.back().t_end_s, 3.25, 1e-9);
}

TEST(PeristalsisReport, LateMinimumFailsTheTravelCheck) {
  Synthetic s;
  s.plane_lag_s[6] = 0.25;  // at t = 2.0 s, still after plane 5 (1.55 s), before plane 7 (2.05 s)
  const auto& tr = report_of("late", s).travel;
  EXPECT_TRUE(tr.times_increasing);
  EXPECT_NEAR(tr.max_abs_lag_s, 0.25, 1e-9);
  EXPECT_EQ(tr.verdict, Verdict::Fail);

  s.plane_lag_s[6] = 0.35;  // at 2.1 s, after plane 7's minimum: out of order
  const auto& order = report_of("order", s).travel;
  EXPECT_FALSE(order.times_increasing);
  EXPECT_EQ(order.verdict, Verdict::Fail);
}

TEST(PeristalsisReport, WaveTheWrongWayFailsTheTravelCheck) {
  // Plane p's minimum at plane (15 - p)'s t_avg: the wave runs from the pylorus to the fundus.
  Synthetic s;
  for (int p = 4; p <= 11; ++p) s.plane_lag_s[p] = t_avg(15 - p) - t_avg(p);
  const auto& tr = report_of("backward", s).travel;
  EXPECT_FALSE(tr.times_increasing);
  EXPECT_NEAR(tr.speed_ratio, -1, 1e-9);
  EXPECT_EQ(tr.verdict, Verdict::Fail);
}

TEST(PeristalsisReport, WaveAtTheWrongSpeedFailsTheSpeedCheck) {
  // Lags from -0.15 s (plane 4) to +0.15 s (plane 11): each |lag| < 0.2 s and in order, but
  // the ring needs 2.05 s for the 1.75 s of the schedule: speed ratio 1.75 / 2.05 = 0.854.
  Synthetic s;
  for (int p = 4; p <= 11; ++p) s.plane_lag_s[p] = -0.15 + 0.3 * (p - 4) / 7.0;
  const auto& tr = report_of("slow", s).travel;
  EXPECT_TRUE(tr.times_increasing);
  EXPECT_NEAR(tr.max_abs_lag_s, 0.15, 1e-9);
  EXPECT_NEAR(tr.speed_ratio, 1.75 / 2.05, 2e-3);  // minima on the 5 ms rows
  EXPECT_EQ(tr.verdict, Verdict::Fail) << tr.reason;
  EXPECT_NE(tr.reason.find("outside 10%"), std::string::npos) << tr.reason;

  // Without plane frames the speed cannot be measured: not judged, not passed.
  ReportSetup no_frames = setup();
  no_frames.planes.clear();
  const auto& unknown = report_of("no_frames", {}, no_frames).travel;
  EXPECT_EQ(unknown.verdict, Verdict::NotJudged) << unknown.reason;
}

TEST(PeristalsisReport, WallThatDoesNotMoveFailsTheTravelCheck) {
  Synthetic s;
  s.frozen_wall = true;
  const PeristalsisReport rep = report_of("frozen", s);
  EXPECT_EQ(rep.travel.timed_planes, 0);
  EXPECT_EQ(rep.travel.verdict, Verdict::Fail);
  EXPECT_EQ(rep.overall(), Verdict::Fail);
  // The pylorus does not close either: closure 0 vs the static 0.32.
  EXPECT_NEAR(rep.pylorus.mean_relative_area, 1, 1e-12);
  EXPECT_EQ(rep.pylorus.verdict, Verdict::Fail);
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
  EXPECT_EQ(tr.verdict, Verdict::Pass) << tr.reason;

  s.plane_depth[4] = 0.06;  // deep enough to be timed: its 0.4 s lag fails the check
  EXPECT_EQ(report_of("weak_timed", s).travel.verdict, Verdict::Fail);
}

TEST(PeristalsisReport, RetrogradeJetAtTheRingDuringTheWave) {
  const auto& jet = report_of("jet", {}).jet;
  EXPECT_NEAR(jet.wave_start_s, 1.0, 1e-12);
  EXPECT_NEAR(jet.wave_end_s, 3.25, 1e-12);
  EXPECT_NEAR(jet.wave_time_s, 2.25, 1e-9);
  // Retrograde in rows 300..600 (t = 1.5 .. 3.0 s); the trapezoid gives the intervals on
  // either side half weight: 1.5 s + 2 * kDt / 2.
  EXPECT_NEAR(jet.retrograde_time_s, 1.5 + kDt, 1e-9);
  EXPECT_NEAR(jet.retrograde_time_fraction, (1.5 + kDt) / 2.25, 1e-9);
  EXPECT_LT(jet.ring_volume_m3, 0);
  EXPECT_NEAR(jet.peak_retrograde_speed_m_s, 0.07, 1e-12);
  EXPECT_NEAR(jet.peak_retrograde_time_s, 2.30, 1e-9);
  EXPECT_EQ(jet.peak_retrograde_plane, 8);
  EXPECT_NEAR(jet.peak_retrograde_min_speed_m_s, 0.2, 1e-12);  // 0.01 - 0.01 - 0.2 at plane 10
  EXPECT_NEAR(jet.peak_retrograde_min_time_s, 1.2, 1e-9);
  EXPECT_EQ(jet.peak_retrograde_min_plane, 10);
  EXPECT_EQ(jet.verdict, Verdict::Pass) << jet.reason;
}

TEST(PeristalsisReport, JetInTheWrongDirectionFails) {
  Synthetic s;
  s.jet_sign = -1;  // axial_mean > 0 at the ring during the 1.5 .. 3.0 s part of the wave
  const PeristalsisReport rep = report_of("forward_jet", s);
  EXPECT_NEAR(rep.jet.retrograde_time_fraction, 1 - (1.5 + kDt) / 2.25, 1e-9);
  EXPECT_GT(rep.jet.ring_volume_m3, 0);
  EXPECT_EQ(rep.jet.verdict, Verdict::Fail) << rep.jet.reason;
  // The cavity beyond each ring still fills as the true flux says: the reversed section flux
  // contradicts it.
  EXPECT_GT(rep.ring_flux.max_error_relative, 1);
  EXPECT_EQ(rep.ring_flux.verdict, Verdict::Fail) << rep.ring_flux.reason;
}

TEST(PeristalsisReport, RingFluxFillsTheCavityBeyondEachPlane) {
  const auto& rf = report_of("ring_flux", {}).ring_flux;
  ASSERT_EQ(rf.planes.size(), 8u);  // the wave's planes 4..11
  for (const auto& b : rf.planes) {
    EXPECT_GT(b.swing_m3, 1e-7) << b.plane;
    EXPECT_LT(b.error_relative, 1e-9) << b.plane;
  }
  EXPECT_EQ(rf.verdict, Verdict::Pass) << rf.reason;

  // Fluid slipping through the wall: the cavity beyond plane 8 loses half its swing more
  // than its flux says, linearly over the run.
  PeristalsisRun run = read_peristalsis_run(write_run("slip", {}));
  SectionSeries& p8 = run.sections.at(5);
  ASSERT_EQ(p8.plane, 8);
  double swing = 0;
  for (double v : p8.distal_volume_m3) swing = std::max(swing, std::abs(v - p8.distal_volume_m3[0]));
  for (std::size_t r = 0; r < run.t_s.size(); ++r) p8.distal_volume_m3[r] -= 0.5 * swing * run.t_s[r] / 4;
  const auto& slip = compute_peristalsis_report(run, setup()).ring_flux;
  EXPECT_EQ(slip.worst_plane, 8);
  EXPECT_GT(slip.max_error_relative, 0.5 / 1.5);  // the drift also widens the swing
  EXPECT_EQ(slip.verdict, Verdict::Fail) << slip.reason;

  // A run from before the distal volumes were written: not judged.
  for (auto& sec : run.sections) sec.distal_volume_m3.clear();
  const auto& old = compute_peristalsis_report(run, setup()).ring_flux;
  EXPECT_EQ(old.verdict, Verdict::NotJudged);
  EXPECT_NE(old.reason.find("no distal_volume_<i>_m3 columns"), std::string::npos) << old.reason;
}

TEST(PeristalsisReport, PylorusFluxMatchesTheOutflowOverTheHold) {
  const auto& fx = report_of("flux", {}).flux;
  EXPECT_NEAR(fx.t_start_s, 1.25, 1e-12);  // t_hold + 0.25 s settling
  EXPECT_NEAR(fx.t_end_s, 4.0, 1e-9);
  ASSERT_EQ(fx.balances.size(), 1u);
  EXPECT_NEAR(fx.balances[0].target_m3, kOutflowRate * 2.75, 1e-15);
  EXPECT_NEAR(fx.balances[0].flux_integral_m3, kOutflowRate * 2.75, 1e-15);
  EXPECT_LT(fx.balances[0].error_relative, 1e-9);
  EXPECT_EQ(fx.verdict, Verdict::Pass) << fx.reason;
}

TEST(PeristalsisReport, SignFlippedOutflowFails) {
  Synthetic s;
  s.outflow_sign = -1;  // the cavity still loses volume, but the outflow says it gains
  const PeristalsisReport rep = report_of("flipped", s);
  EXPECT_LT(rep.outflow.outflow_m3, 0);
  EXPECT_EQ(rep.outflow.verdict, Verdict::Fail) << rep.outflow.reason;
  // The pyloric section's flux still goes toward the duodenum: |Q - (-Q)| / Q = 200% off.
  EXPECT_NEAR(rep.flux.balances.at(0).error_relative, 2, 1e-9);
  EXPECT_EQ(rep.flux.verdict, Verdict::Fail);
  EXPECT_EQ(rep.overall(), Verdict::Fail);
}

TEST(PeristalsisReport, PylorusFluxAgainstAWrongOutflowFails) {
  // The section flux says 1e-6 m^3/s toward the duodenum; the cap's cumulative outflow grows
  // at only 0.7e-6 (the cavity loses the same): 30% off.
  PeristalsisRun run = read_peristalsis_run(write_run("cap_mismatch", {}));
  for (std::size_t r = 0; r < run.t_s.size(); ++r) {
    run.outflow_m3[r] *= 0.7;
    run.outflow_rate_m3_s[r] *= 0.7;
    run.cavity_volume_m3[r] = kV0 - run.outflow_m3[r];
  }
  const auto& fx = compute_peristalsis_report(run, setup()).flux;
  EXPECT_NEAR(fx.balances.at(0).error_relative, 0.3, 1e-9);
  EXPECT_EQ(fx.verdict, Verdict::Fail) << fx.reason;
}

TEST(PeristalsisReport, VolumeBalanceAtEveryTimeAndLeaksFail) {
  const auto& ok = report_of("balance", {}).outflow;
  EXPECT_NEAR(ok.initial_volume_m3, kV0, 1e-18);
  EXPECT_NEAR(ok.outflow_m3, kOutflowRate * 4, 1e-18);
  EXPECT_NEAR(ok.max_outflow_m3, kOutflowRate * 4, 1e-18);
  EXPECT_NEAR(ok.volume_change_m3, -kOutflowRate * 4, 1e-18);
  EXPECT_LT(ok.max_balance_error_relative, 1e-9);
  EXPECT_EQ(ok.verdict, Verdict::Pass) << ok.reason;

  // The cavity loses outflow / 0.95: |dV + Q| / max Q = 1/0.95 - 1 at the end, where Q is largest.
  Synthetic s;
  s.volume_loss_per_outflow = 1 / 0.95;
  const auto& leak = report_of("leak5", s).outflow;
  EXPECT_NEAR(leak.max_balance_error_relative, 1 / 0.95 - 1, 1e-9);
  EXPECT_NEAR(leak.max_balance_error_time_s, 4.0, 1e-9);
  EXPECT_NEAR(leak.end_balance_error_relative, 1 / 0.95 - 1, 1e-9);
  EXPECT_EQ(leak.verdict, Verdict::Fail);

  // A balance that holds at the end but not on the way: the cavity dips by 10% of the final
  // outflow at t = 2 s and recovers.
  PeristalsisRun run = read_peristalsis_run(write_run("midway", {}));
  for (std::size_t r = 0; r < run.t_s.size(); ++r)
    run.cavity_volume_m3[r] -= 0.1 * kOutflowRate * 4 * std::exp(-std::pow((run.t_s[r] - 2) / 0.1, 2));
  const auto& midway = compute_peristalsis_report(run, setup()).outflow;
  EXPECT_LT(midway.end_balance_error_relative, 1e-9);
  EXPECT_NEAR(midway.max_balance_error_relative, 0.1, 1e-9);
  EXPECT_NEAR(midway.max_balance_error_time_s, 2.0, 1e-9);
  EXPECT_EQ(midway.verdict, Verdict::Fail);

  // A leak: the cavity drifts, nothing leaves.
  Synthetic drift;
  drift.leak = true;
  const auto& none = report_of("drift", drift).outflow;
  EXPECT_EQ(none.outflow_m3, 0);
  EXPECT_EQ(none.verdict, Verdict::Fail) << none.reason;
}

TEST(PeristalsisReport, UnresolvedPylorusIsNotJudgedAndSaysWhy) {
  ReportSetup coarse = setup();
  coarse.h_m = 0.014;  // 4h = 5.6 cm >= d = 2 sqrt(2.2e-3 / pi) = 5.29 cm
  const PeristalsisReport rep = report_of("coarse", {}, coarse);
  EXPECT_NEAR(rep.pylorus.diameter_m, 2 * std::sqrt(area0(12) / M_PI), 1e-12);
  EXPECT_FALSE(rep.pylorus.resolved);
  EXPECT_EQ(rep.outflow.verdict, Verdict::NotJudged);
  EXPECT_NE(rep.outflow.reason.find("outflow unresolved (kernel 4h = 5.6 cm wider than the pylorus d = 5.29 cm)"),
            std::string::npos)
      << rep.outflow.reason;
  EXPECT_EQ(rep.flux.verdict, Verdict::NotJudged);
  // The closure is measured and compared, but not judged: the kernel spans the canal.
  EXPECT_NEAR(rep.pylorus.closure_error, std::abs(0.30 - 0.32) / 0.32, 1e-9);
  EXPECT_EQ(rep.pylorus.verdict, Verdict::NotJudged);
  EXPECT_NE(rep.pylorus.reason.find("pylorus unresolved (kernel 4h = 5.6 cm"), std::string::npos) << rep.pylorus.reason;
  EXPECT_EQ(rep.overall(), Verdict::NotJudged);
  // Not judged does not hide a failure elsewhere.
  Synthetic s;
  s.jet_sign = -1;
  EXPECT_EQ(report_of("coarse_forward", s, coarse).overall(), Verdict::Fail);
}

TEST(PeristalsisReport, PylorusClosureAgainstTheStaticReference) {
  const auto& ok = report_of("closure", {}).pylorus;
  EXPECT_EQ(ok.plane, 12);
  EXPECT_NEAR(ok.hold_start_s, 1.25, 1e-12);
  EXPECT_NEAR(ok.mean_relative_area, kPylorusHeld, 1e-12);
  EXPECT_NEAR(ok.static_relative_area, 0.68, 1e-12);
  EXPECT_NEAR(ok.closure_error, std::abs(0.30 - 0.32) / 0.32, 1e-9);
  EXPECT_EQ(ok.verdict, Verdict::Pass) << ok.reason;

  // The static wall closes to 40%: the run's 30% closure is half of its 60%.
  ReportSetup deeper = setup();
  deeper.pylorus_reference->static_area_m2 = 0.4 * area0(12);
  const auto& bad = report_of("closure_bad", {}, deeper).pylorus;
  EXPECT_NEAR(bad.closure_error, 0.5, 1e-9);
  EXPECT_EQ(bad.verdict, Verdict::Fail);

  // A static solve that stopped short is no reference.
  ReportSetup unconverged = setup();
  unconverged.pylorus_reference->converged = false;
  const auto& stopped = report_of("closure_unconverged", {}, unconverged).pylorus;
  EXPECT_EQ(stopped.verdict, Verdict::NotJudged);
  EXPECT_NE(stopped.reason.find("the static solve did not converge"), std::string::npos) << stopped.reason;

  // No reference: the measured closure is reported, the check is not judged, the note says why.
  ReportSetup none = setup();
  none.pylorus_reference.reset();
  none.pylorus_reference_note = "the static solve is not available";
  const auto& missing = report_of("closure_none", {}, none).pylorus;
  EXPECT_EQ(missing.verdict, Verdict::NotJudged);
  EXPECT_NEAR(missing.mean_relative_area, kPylorusHeld, 1e-12);
  EXPECT_NE(missing.reason.find("static reference missing (the static solve is not available)"), std::string::npos)
      << missing.reason;
}

TEST(PeristalsisReport, WallDetFDistributionAndBound) {
  const auto& ok = report_of("wall", {}).wall;
  EXPECT_NEAR(ok.max_J_deviation_p01, 1e-4, 1e-15);
  EXPECT_NEAR(ok.max_J_deviation_p50, 5e-3, 1e-15);
  EXPECT_NEAR(ok.max_J_deviation_p99, 0.1, 1e-12);
  EXPECT_NEAR(ok.max_J_deviation_p99_time_s, 2.30, 1e-9);
  EXPECT_NEAR(ok.min_det_F, 0.7, 1e-12);
  EXPECT_EQ(ok.verdict, Verdict::Pass) << ok.reason;

  Synthetic s;
  s.J_p99_factor = 2.5;  // max P99 0.25 > 0.2
  const auto& bad = report_of("wall_soft", s).wall;
  EXPECT_NEAR(bad.max_J_deviation_p99, 0.25, 1e-12);
  EXPECT_EQ(bad.verdict, Verdict::Fail);
}

TEST(PeristalsisReport, EnergyBudgetClosesAndDoubledActivationFails) {
  const auto& ok = report_of("energy", {}).energy;
  const double w_max = activation_work(4);                     // W_act grows until t = 4 s
  EXPECT_NEAR(ok.max_activation_work_J, w_max, 1e-5 * w_max);  // the trapezoid rule on 801 rows
  EXPECT_NEAR(ok.final_viscous_dissipation_J, 0.3 * w_max, 1e-5 * w_max);
  EXPECT_NEAR(ok.final_energy_J - ok.initial_energy_J, 0.6 * w_max, 1e-12);
  EXPECT_NEAR(ok.final_residual_J, -0.1 * w_max, 1e-5 * w_max);
  EXPECT_NEAR(ok.max_abs_residual_relative, 0.1, 1e-5);
  // With the numerical dissipation the budget closes to the quadrature of W_act.
  ASSERT_TRUE(ok.has_closure_terms);
  EXPECT_NEAR(ok.final_advection_work_J, -0.1 * w_max, 1e-5 * w_max);
  EXPECT_LT(ok.max_abs_closed_residual_relative, 1e-5);
  EXPECT_EQ(ok.verdict, Verdict::Pass) << ok.reason;

  // Doubled activation power: residual -1.1 W_act against max 2 W_act.
  Synthetic s;
  s.activation_factor = 2;
  const auto& doubled = report_of("energy_doubled", s).energy;
  EXPECT_NEAR(doubled.max_abs_residual_relative, 0.55, 1e-5);
  EXPECT_NEAR(doubled.max_abs_closed_residual_relative, 0.5, 1e-5);
  EXPECT_EQ(doubled.verdict, Verdict::Fail);

  // Halved: energy appears from nowhere, residual +0.4 W_act against max 0.5 W_act.
  s.activation_factor = 0.5;
  const auto& halved = report_of("energy_halved", s).energy;
  EXPECT_NEAR(halved.max_abs_residual_relative, 0.8, 1e-5);
  EXPECT_GT(halved.final_residual_J, 0);
  EXPECT_EQ(halved.verdict, Verdict::Fail);

  // Numerical dissipation that the advection power does not account for (10% of W_act more
  // lost than the scheme reports): the closure fails.
  PeristalsisRun run = read_peristalsis_run(write_run("energy_unaccounted", {}));
  for (std::size_t r = 0; r < run.t_s.size(); ++r) run.advection_power_W[r] = 0;
  const auto& unaccounted = compute_peristalsis_report(run, setup()).energy;
  EXPECT_NEAR(unaccounted.max_abs_residual_relative, 0.1, 1e-5);
  EXPECT_NEAR(unaccounted.max_abs_closed_residual_relative, 0.1, 1e-5);
  EXPECT_EQ(unaccounted.verdict, Verdict::Fail) << unaccounted.reason;

  // A run from before the advection power was written: the budget cannot be closed, so it is
  // not judged (its residual mixes numerical dissipation with any real error), and it says so.
  run.advection_power_W.clear();
  run.projection_energy_loss_J.clear();
  const auto& plain = compute_peristalsis_report(run, setup()).energy;
  EXPECT_FALSE(plain.has_closure_terms);
  EXPECT_EQ(plain.verdict, Verdict::NotJudged) << plain.reason;
  EXPECT_NE(plain.reason.find("the budget cannot be closed"), std::string::npos) << plain.reason;
}

TEST(PeristalsisReport, PhysicalChecksAndInvertedElement) {
  const auto& ok = report_of("physical", {}).physical;
  EXPECT_TRUE(ok.all_finite);
  EXPECT_EQ(ok.rows_with_inverted_elements, 0);
  const double e_end = 0.6 * activation_work(4);  // elastic + fluid KE (the wall's KE is part of it)
  EXPECT_NEAR(ok.max_total_energy_J, e_end, 1e-15);
  EXPECT_NEAR(ok.max_total_energy_time_s, 4.0, 1e-9);
  EXPECT_NEAR(ok.final_total_energy_J, e_end, 1e-15);
  EXPECT_EQ(ok.verdict, Verdict::Pass);

  Synthetic s;
  s.inverted_row = 400;
  const PeristalsisReport bad = report_of("inverted", s);
  EXPECT_EQ(bad.physical.rows_with_inverted_elements, 1);
  EXPECT_EQ(bad.physical.max_inverted_elements, 2);
  EXPECT_NEAR(bad.wall.min_det_F, -0.1, 1e-12);
  EXPECT_EQ(bad.physical.verdict, Verdict::Fail);
  EXPECT_EQ(bad.overall(), Verdict::Fail);

  // Columns built in memory can hold what the reader rejects.
  PeristalsisRun run = read_peristalsis_run(write_run("nan", {}));
  run.elastic_energy_J[100] = std::nan("");
  const auto& nan = compute_peristalsis_report(run, setup()).physical;
  EXPECT_FALSE(nan.all_finite);
  EXPECT_TRUE(std::isnan(nan.max_total_energy_J));
  EXPECT_EQ(nan.verdict, Verdict::Fail);
}

TEST(PeristalsisReport, CostFromSummaryOrDiagnostics) {
  const auto& csv = report_of("cost_csv", {}).cost;
  EXPECT_FALSE(csv.from_run_summary);
  EXPECT_EQ(csv.steps, 800);
  EXPECT_NEAR(csv.wall_s, 85, 1e-9);
  EXPECT_NEAR(csv.wall_per_step_s, 0.1, 1e-12);

  Synthetic s;
  s.run_summary = true;
  const auto& sum = report_of("cost_json", s).cost;
  EXPECT_TRUE(sum.from_run_summary);
  EXPECT_EQ(sum.steps, 800);
  EXPECT_NEAR(sum.wall_s, 120, 1e-12);
  EXPECT_NEAR(sum.wall_per_step_s, 100.0 / 800, 1e-12);
  ASSERT_TRUE(sum.summary);
  EXPECT_EQ(sum.summary->structure_elements, 20000);
  EXPECT_NEAR(sum.summary->coupling_s, 30, 1e-12);
}

TEST(PeristalsisReport, UnfinishedRunKeepsTheCommonRowsAndTimesOnlyTheWindowsItCovers) {
  Synthetic s;
  s.section_rows = 500;  // t = 0 .. 2.495 s
  const std::string dir = write_run("running", s);
  // The solver is halfway through writing the next row.
  std::ofstream(fs::path(dir) / "sections.csv", std::ios::app) << "500,2.5,0.00";
  const PeristalsisRun run = read_peristalsis_run(dir);
  EXPECT_EQ(run.t_s.size(), 500u);
  EXPECT_EQ(run.sections.front().area_m2.size(), 500u);
  // Planes 4..7 (t_b <= 2.25 s) are timed; 8..11 end later, their "minimum" is the last row.
  const auto& tr = compute_peristalsis_report(run, setup()).travel;
  EXPECT_EQ(tr.timed_planes, 4);
  for (const auto& p : tr.planes) EXPECT_EQ(p.window_covered, p.plane <= 7) << p.plane;
  EXPECT_EQ(tr.verdict, Verdict::Pass) << tr.reason;
  EXPECT_NE(tr.reason.find("(4 windows after the last row)"), std::string::npos) << tr.reason;
}

TEST(PeristalsisReport, BrokenFilesNameTheCulprit) {
  Synthetic missing;
  missing.omit_column = "activation_power_W";
  const std::string e1 = read_error("missing", missing);
  EXPECT_NE(e1.find("diagnostics.csv: no column \"activation_power_W\""), std::string::npos) << e1;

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

TEST(PeristalsisReport, SummaryFilesSayWhatPassedAndWhy) {
  Synthetic s;
  s.run_summary = true;
  s.J_p99_factor = 2.5;  // one failure, to see it named
  const std::string dir = write_run("summary", s);
  ReportSetup su = setup();
  su.h_m = 0.014;  // and the outflow not judged
  write_peristalsis_summary(compute_peristalsis_report(read_peristalsis_run(dir), su), dir);

  std::ifstream in(fs::path(dir) / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("verdict").get<std::string>(), "FAIL");
  EXPECT_FALSE(j.at("pass").get<bool>());
  EXPECT_EQ(j.at("failed"), nlohmann::json::array({"wall_det_F"}));
  EXPECT_EQ(j.at("not_judged"),
            nlohmann::json::array({"pyloric_flux_balance", "pylorus_closure", "outflow_volume_balance"}));
  EXPECT_EQ(j.at("contraction_travels").at("verdict").get<std::string>(), "PASS");
  EXPECT_EQ(j.at("contraction_travels").at("planes").size(), 8u);
  EXPECT_NEAR(j.at("contraction_travels").at("planes")[4].at("t_min_area_s").get<double>(), 2.30, 1e-9);
  EXPECT_NEAR(j.at("contraction_travels").at("measured_speed_m_s").get<double>(), 0.08, 1e-9);
  EXPECT_NEAR(j.at("retrograde_jet").at("peak_retrograde_speed_m_s").get<double>(), 0.07, 1e-12);
  EXPECT_NEAR(j.at("outflow_volume_balance").at("outflow_m3").get<double>(), 4 * kOutflowRate, 1e-18);
  EXPECT_EQ(j.at("outflow_volume_balance").at("verdict").get<std::string>(), "NOT JUDGED");
  EXPECT_NEAR(j.at("wall_det_F").at("max_J_deviation_p99").get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(j.at("energy_budget").at("max_abs_residual_relative").get<double>(), 0.1, 1e-5);
  EXPECT_NEAR(j.at("pylorus_closure").at("reference").at("static_area_m2").get<double>(), 0.68 * area0(12), 1e-15);
  EXPECT_EQ(j.at("cost").at("source").get<std::string>(), "run_summary.json");
  EXPECT_NEAR(j.at("cost").at("share_of_stepping").at("structure_forces").get<double>(), 0.4, 1e-12);

  std::ifstream md_in(fs::path(dir) / "summary.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("**Overall: FAIL** - 5 passed, 1 failed, 3 not judged"), std::string::npos) << md;
  EXPECT_NE(md.find("- **PASS** 1. The contraction travels with the schedule: 8 of 8 planes"), std::string::npos);
  EXPECT_NE(md.find("- **FAIL** 7. The wall stays nearly incompressible: max over time of the P99"), std::string::npos);
  EXPECT_NE(md.find("- **NOT JUDGED** 6. Some volume leaves, and the cavity loses what leaves:"), std::string::npos);
  EXPECT_NE(md.find("outflow unresolved (kernel 4h = 5.6 cm wider than the pylorus d = 5.29 cm): not judged"),
            std::string::npos);
  EXPECT_NE(md.find("ring speed 8 cm/s vs schedule 8 cm/s"), std::string::npos);
  EXPECT_NE(md.find("## 1. The contraction travels: **PASS**"), std::string::npos);
}

TEST(PeristalsisReport, CommandLineNeedsTheRunsOwnCase) {
  // The schedule, h and the planes come from RUN_DIR/case.resolved.json: a folder without it
  // is bad input (exit 1, one line naming the file), and the old --activation flag is gone.
  const std::string dir = write_run("cli", {});
  const std::string gisim = std::string(GISIM_TOOLS_DIR) + "/gisim";
  const std::string log = dir + "/cli.log";
  const auto run = [&](const std::string& args) {
    const int status = std::system((gisim + " report " + args + " > " + log + " 2>&1").c_str());
    std::ifstream in(log);
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                          std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  };
  const auto [code, text] = run(dir);
  EXPECT_EQ(code, 1);
  EXPECT_NE(text.find(dir + "/case.resolved.json: cannot open the file"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  const auto [old_code, old_text] = run(dir + " --activation " + GISIM_DATA_DIR + "/activation_table2.json");
  EXPECT_EQ(old_code, 1);
  EXPECT_NE(old_text.find("--activation"), std::string::npos) << old_text;
}
