// Example 1 end to end at the smoke preset (pipelines/peristalsis.mk, PRESET=smoke: 8 mm
// mesh, h = 7 mm), on the run the peristalsis_smoke_run fixture made:
//  - the summary.json that `gisim report` wrote: what this grid can judge passes (the wave
//    travels at the schedule's speed, a retrograde jet, the ring flux fills the cavity beyond
//    each plane, det F, the energy budget, nothing unphysical), and what it cannot is NOT JUDGED, not passed: the IB
//    kernel (4h = 2.8 cm) is wider than the 1.6 cm pylorus, so the outflow and the pyloric flux are unresolved;
//  - copies of the run's CSVs made wrong on purpose (a frozen wall, a reversed jet, a wave
//    running backwards, a doubled activation power, a soft wall, a flipped outflow, a leak):
//    each fails its check.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include "libsolver/analysis/peristalsis_report.hpp"
#include "libsolver/io/wall_view.hpp"

using namespace gisim::solver;
namespace fs = std::filesystem;

namespace {

const std::string kResults = GISIM_PERISTALSIS_SMOKE;
const std::string kRun = kResults + "/run";

nlohmann::json summary() {
  std::ifstream in(kResults + "/summary.json");
  EXPECT_TRUE(in.good()) << "no summary.json: did the peristalsis_smoke_run fixture run?";
  return nlohmann::json::parse(in);
}

std::string verdict(const nlohmann::json& observation) { return observation.at("verdict").get<std::string>(); }

/// The smoke run's case, read once (it validates the mesh).
const ReportSetup& smoke_setup() {
  static const ReportSetup s = report_setup(load_run_case(kRun));
  return s;
}

/// How a copy differs from the run: header names renamed, and the values of selected
/// columns edited (x the value, x0 the column's row-0 value).
struct Perturbation {
  std::function<std::string(const std::string&)> rename = [](const std::string& n) { return n; };
  std::function<bool(const std::string&)> select = [](const std::string&) { return false; };
  std::function<double(double x, double x0)> edit = [](double x, double) { return x; };
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  return out;
}

void copy_csv(const fs::path& from, const fs::path& to, const Perturbation& p) {
  std::ifstream in(from);
  std::ofstream out(to);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = split(line);
  for (std::size_t c = 0; c < names.size(); ++c) out << (c ? "," : "") << p.rename(names[c]);
  out << "\n";
  std::vector<double> first(names.size());
  for (bool row0 = true; std::getline(in, line); row0 = false) {
    std::vector<std::string> fields = split(line);
    for (std::size_t c = 0; c < fields.size() && c < names.size(); ++c) {
      if (!p.select(names[c])) continue;
      const double x = std::stod(fields[c]);
      if (row0) first[c] = x;
      std::ostringstream o;
      o.precision(17);
      o << p.edit(x, first[c]);
      fields[c] = o.str();
    }
    for (std::size_t c = 0; c < fields.size(); ++c) out << (c ? "," : "") << fields[c];
    out << "\n";
  }
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("gisim_smoke_" + name + "_" + std::to_string(getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

/// The report of a copy of the smoke run with `diag` applied to diagnostics.csv and `sec` to
/// sections.csv.
PeristalsisReport perturbed(const std::string& name, const Perturbation& diag, const Perturbation& sec,
                            const ReportSetup& setup = smoke_setup()) {
  const TempDir dir(name);
  copy_csv(fs::path(kRun) / "diagnostics.csv", dir.path / "diagnostics.csv", diag);
  copy_csv(fs::path(kRun) / "sections.csv", dir.path / "sections.csv", sec);
  return compute_peristalsis_report(read_peristalsis_run(dir.path.string()), setup);
}

bool starts_ends(const std::string& n, const std::string& pre, const std::string& post) {
  return n.size() > pre.size() + post.size() && n.compare(0, pre.size(), pre) == 0 &&
         n.compare(n.size() - post.size(), post.size(), post) == 0;
}
bool is_area(const std::string& n) { return starts_ends(n, "area_", "_m2"); }
bool is_axial(const std::string& n) { return starts_ends(n, "axial_", "_m_s"); }
Perturbation scale(const std::string& column, double factor) {
  Perturbation p;
  p.select = [column](const std::string& n) { return n == column; };
  p.edit = [factor](double x, double) { return factor * x; };
  return p;
}

}  // namespace

TEST(PeristalsisSmoke, ContractionTravelsAtTheScheduleSpeed) {
  const auto t = summary().at("contraction_travels");
  RecordProperty("timed_planes", t.at("timed_planes").get<int>());
  RecordProperty("max_abs_lag_s", std::to_string(t.at("max_abs_lag_s").get<double>()));
  RecordProperty("speed_ratio", std::to_string(t.at("speed_ratio").get<double>()));
  EXPECT_EQ(verdict(t), "PASS") << t.at("reason");
  EXPECT_GE(t.at("timed_planes").get<int>(), 5);            // planes 6-11 narrow by 8-40% at this grid
  EXPECT_NEAR(t.at("speed_ratio").get<double>(), 1, 0.05);  // measured 1.01
  // At each Gaussian plane's t_avg that plane is the ring (the narrowest). In between the ring
  // can flicker: plane 11 beside the held pylorus is already narrowed before its window.
  for (const auto& p : t.at("planes")) {
    const double t_avg = p.at("t_avg_s").get<double>();
    int ring = 0;
    for (const auto& r : t.at("ring"))
      if (r.at("t_start_s").get<double>() <= t_avg && t_avg <= r.at("t_end_s").get<double>())
        ring = r.at("plane").get<int>();
    EXPECT_EQ(ring, p.at("plane").get<int>()) << "at t = " << t_avg << " s";
  }
}

TEST(PeristalsisSmoke, RetrogradeJetAtTheContractingRing) {
  const auto j = summary().at("retrograde_jet");
  RecordProperty("retrograde_time_fraction", std::to_string(j.at("retrograde_time_fraction").get<double>()));
  RecordProperty("peak_retrograde_speed_m_s", std::to_string(j.at("peak_retrograde_speed_m_s").get<double>()));
  EXPECT_EQ(verdict(j), "PASS") << j.at("reason");
  EXPECT_GT(j.at("peak_retrograde_speed_m_s").get<double>(), 0.01);  // cm/s jets, not noise (measured 4 cm/s)
  EXPECT_GT(j.at("retrograde_time_fraction").get<double>(), 0.6);    // measured 0.71
}

TEST(PeristalsisSmoke, RingFluxFillsTheCavityBeyondEachWavePlane) {
  const auto r = summary().at("ring_flux_balance");
  RecordProperty("ring_flux_max_error_relative", std::to_string(r.at("max_error_relative").get<double>()));
  EXPECT_EQ(verdict(r), "PASS") << r.at("reason");
  EXPECT_EQ(r.at("planes").size(), 8u);
}

TEST(PeristalsisSmoke, OutflowAndPyloricFluxAreNotJudgedAtThisGrid) {
  const auto s = summary();
  const auto o = s.at("outflow_volume_balance");
  EXPECT_EQ(verdict(o), "NOT JUDGED");
  EXPECT_FALSE(o.at("resolved").get<bool>());
  EXPECT_NE(o.at("reason").get<std::string>().find(
                "outflow unresolved (kernel 4h = 2.8 cm wider than the pylorus d = 1.59 cm)"),
            std::string::npos)
      << o.at("reason");
  EXPECT_EQ(verdict(s.at("pyloric_flux_balance")), "NOT JUDGED");
  // What is measured is still reported: a small volume leaves.
  EXPECT_GT(o.at("outflow_m3").get<double>(), 0);
  EXPECT_LT(o.at("outflow_fraction_of_initial_volume").get<double>(), 0.01);
  EXPECT_NE(s.at("verdict").get<std::string>(), "PASS");  // not judged is not a pass
}

TEST(PeristalsisSmoke, PylorusNarrowsButItsClosureIsNotJudgedAtThisGrid) {
  const auto p = summary().at("pylorus_closure");
  RecordProperty("pylorus_mean_relative_area", std::to_string(p.at("mean_relative_area").get<double>()));
  EXPECT_EQ(verdict(p), "NOT JUDGED") << p.at("reason");
  EXPECT_EQ(p.at("plane").get<int>(), 12);
  EXPECT_LT(p.at("mean_relative_area").get<double>(), 0.95);  // measured 0.89: it does narrow
  EXPECT_GT(p.at("mean_relative_area").get<double>(), 0.5);
  // `gisim report` solved the wall alone: it closes further (0.79) than the coupled run, whose
  // 2.8 cm kernel spans the 1.6 cm canal.
  ASSERT_FALSE(p.at("reference").is_null()) << p.at("reason");
  EXPECT_TRUE(p.at("reference").at("converged").get<bool>());
  RecordProperty("pylorus_static_relative_area", std::to_string(p.at("static_relative_area").get<double>()));
  EXPECT_LT(p.at("static_relative_area").get<double>(), p.at("mean_relative_area").get<double>());
  EXPECT_GT(p.at("static_relative_area").get<double>(), 0.64);  // the 0.8 rest length squared at most
}

TEST(PeristalsisSmoke, WallAndEnergyBudget) {
  const auto s = summary();
  const auto w = s.at("wall_det_F"), e = s.at("energy_budget"), p = s.at("nothing_unphysical");
  RecordProperty("max_J_deviation_p99", std::to_string(w.at("max_J_deviation_p99").get<double>()));
  RecordProperty("energy_residual_relative", std::to_string(e.at("max_abs_residual_relative").get<double>()));
  EXPECT_EQ(verdict(w), "PASS") << w.at("reason");
  EXPECT_EQ(verdict(e), "PASS") << e.at("reason");
  EXPECT_EQ(verdict(p), "PASS") << p.at("reason");
  EXPECT_EQ(p.at("rows_with_inverted_elements").get<int>(), 0);
  // The scheme only removes energy: the residual at the end is a loss, and it is the advection
  // term's numerical dissipation (with the projections' loss the budget closes: 5e-4 of max W_act).
  EXPECT_LT(e.at("final_residual_J").get<double>(), 0);
  ASSERT_TRUE(e.at("has_closure_terms").get<bool>());
  RecordProperty("energy_closed_residual_relative",
                 std::to_string(e.at("max_abs_closed_residual_relative").get<double>()));
  EXPECT_LT(e.at("max_abs_closed_residual_relative").get<double>(), 1e-3);
}

TEST(PeristalsisSmoke, CopyOfTheRunGivesTheSummarysVerdicts) {
  const PeristalsisReport rep = perturbed("copy", {}, {});
  const auto s = summary();
  EXPECT_EQ(to_string(rep.travel.verdict), verdict(s.at("contraction_travels")));
  EXPECT_EQ(to_string(rep.jet.verdict), verdict(s.at("retrograde_jet")));
  EXPECT_EQ(to_string(rep.ring_flux.verdict), verdict(s.at("ring_flux_balance")));
  EXPECT_EQ(to_string(rep.outflow.verdict), verdict(s.at("outflow_volume_balance")));
  EXPECT_EQ(to_string(rep.energy.verdict), verdict(s.at("energy_budget")));
  EXPECT_NEAR(rep.energy.max_abs_residual_relative, s.at("energy_budget").at("max_abs_residual_relative").get<double>(),
              1e-9);
}

TEST(PeristalsisSmoke, FrozenWallFailsTheTravelCheck) {
  Perturbation frozen;
  frozen.select = is_area;
  frozen.edit = [](double, double x0) { return x0; };
  const auto& tr = perturbed("frozen", {}, frozen).travel;
  EXPECT_EQ(tr.timed_planes, 0);
  EXPECT_EQ(tr.verdict, Verdict::Fail) << tr.reason;
}

TEST(PeristalsisSmoke, WaveRunningBackwardsFailsTheTravelCheck) {
  // Plane p's area is plane (15 - p)'s: the rings contract from the pylorus to the body.
  Perturbation backwards;
  backwards.rename = [](const std::string& n) {
    for (int p = 4; p <= 11; ++p)
      if (n == "area_" + std::to_string(p) + "_m2") return "area_" + std::to_string(15 - p) + "_m2";
    return n;
  };
  const auto& tr = perturbed("backwards", {}, backwards).travel;
  EXPECT_EQ(tr.verdict, Verdict::Fail) << tr.reason;
  EXPECT_FALSE(tr.times_increasing);
}

TEST(PeristalsisSmoke, ReversedJetFails) {
  Perturbation reversed;
  reversed.select = is_axial;
  reversed.edit = [](double x, double) { return -x; };
  const PeristalsisReport rep = perturbed("reversed_jet", {}, reversed);
  EXPECT_LT(rep.jet.retrograde_time_fraction, 0.5);
  EXPECT_GT(rep.jet.ring_volume_m3, 0);
  EXPECT_EQ(rep.jet.verdict, Verdict::Fail) << rep.jet.reason;
  // The wall's own volumes contradict the reversed flux.
  EXPECT_EQ(rep.ring_flux.verdict, Verdict::Fail) << rep.ring_flux.reason;
}

TEST(PeristalsisSmoke, DoubledActivationPowerFailsTheEnergyBudget) {
  const auto& en = perturbed("activation_x2", scale("activation_power_W", 2), {}).energy;
  RecordProperty("doubled_residual_relative", std::to_string(en.max_abs_residual_relative));
  EXPECT_GT(en.max_abs_residual_relative, 0.5);
  EXPECT_EQ(en.verdict, Verdict::Fail) << en.reason;
}

TEST(PeristalsisSmoke, SofterWallFailsTheDetFBound) {
  const auto& wall = perturbed("soft", scale("J_deviation_p99", 2.5), {}).wall;
  EXPECT_EQ(wall.verdict, Verdict::Fail) << wall.reason;
}

TEST(PeristalsisSmoke, FlippedOutflowAndLeakFailWhereTheGridResolvesThePylorus) {
  Perturbation flipped;
  flipped.select = [](const std::string& n) { return n == "outflow_m3" || n == "outflow_rate_m3_s"; };
  flipped.edit = [](double x, double) { return -x; };
  Perturbation leak = flipped;
  leak.edit = [](double, double) { return 0.0; };
  // At h = 7 mm: not judged, never passed.
  EXPECT_EQ(perturbed("flipped", flipped, {}).outflow.verdict, Verdict::NotJudged);
  // The same columns judged as if h were 1 mm (kernel 4 mm < d = 1.6 cm).
  ReportSetup fine = smoke_setup();
  fine.h_m = 1e-3;
  const PeristalsisReport f = perturbed("flipped_fine", flipped, {}, fine);
  EXPECT_EQ(f.outflow.verdict, Verdict::Fail) << f.outflow.reason;
  const PeristalsisReport l = perturbed("leak_fine", leak, {}, fine);
  EXPECT_EQ(l.outflow.verdict, Verdict::Fail) << l.outflow.reason;
}

// The pipeline's 3D stage (gisim render): every view has its four stills, its movie and its
// ParaView state, and the wall picture shows the contracting ring exactly when the frame has
// one: red pixels (lambda up to about 0.72 in the map) in the scene's band, above the colour
// bar, when the frame's smallest lambda is below 0.7, none when it is above 0.8.
TEST(PeristalsisSmoke, WallPicturesShowTheRingWhenTheFrameHasOne) {
  std::ifstream in(kResults + "/pictures/3d/render.json");
  ASSERT_TRUE(in.good()) << "no render.json: did the pipeline's render stage run?";
  const nlohmann::json r = nlohmann::json::parse(in);
  ASSERT_EQ(r.at("views").size(), 3u);
  for (const auto& v : r.at("views")) {
    EXPECT_EQ(v.at("stills").size(), 4u) << v.at("name");
    EXPECT_TRUE(fs::is_regular_file(v.at("mp4").get<std::string>()));
    EXPECT_TRUE(fs::is_regular_file(v.at("gif").get<std::string>()));
    EXPECT_TRUE(fs::is_regular_file(v.at("paraview_state").get<std::string>()));
  }
  const auto& wall = r.at("views").at(0);
  ASSERT_EQ(wall.at("name"), "wall");
  int with_ring = 0, without_ring = 0;
  for (const auto& still : wall.at("stills")) {
    const std::string png = still.get<std::string>();
    // <view>_t<T>.png: the frame nearest T.
    const double t = std::stod(png.substr(png.rfind("_t") + 2));
    const double min_lambda = read_wall_view(nearest_structure_frame(kRun, t).path, "lambda").value.minCoeff();
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName(png.c_str());
    reader->Update();
    int dims[3];
    reader->GetOutput()->GetDimensions(dims);
    EXPECT_EQ(dims[0], 1200);
    EXPECT_EQ(dims[1], 1000);
    auto* rgb = vtkUnsignedCharArray::SafeDownCast(reader->GetOutput()->GetPointData()->GetScalars());
    ASSERT_NE(rgb, nullptr);
    const int c = rgb->GetNumberOfComponents();
    long red = 0;
    // VTK's rows run bottom-up; the band is 15%..91% of the height from the bottom.
    for (int row = int(0.16 * dims[1]); row < int(0.90 * dims[1]); ++row)
      for (int col = 0; col < dims[0]; ++col) {
        const vtkIdType p = (vtkIdType(row) * dims[0] + col) * c;
        const int r_ = rgb->GetValue(p), g = rgb->GetValue(p + 1), b = rgb->GetValue(p + 2);
        // Coloured by the ring's part of the map (red leading green and blue by 60 levels: lambda
        // below about 0.85), not only its deepest red, whose few faces on the coarse smoke mesh
        // vary from one mesh to the next (150 to 354 pixels); the rest of the wall is grey-blue.
        red += r_ > g + 60 && r_ > b + 60;
      }
    if (min_lambda < 0.7) {
      EXPECT_GT(red, 600) << png << ": min lambda " << min_lambda;  // 1334 to 2920 measured
      ++with_ring;
    } else if (min_lambda > 0.8) {
      EXPECT_LT(red, 50) << png << ": min lambda " << min_lambda;
      ++without_ring;
    }
  }
  EXPECT_GE(with_ring, 2) << "the stills at 2.25 and 3 s should catch the ring";
  EXPECT_GE(without_ring, 1) << "the still at 0.5 s should have no ring";
}
