// A whole IBFE run through the case file (gisim run's library path): an open tube whose middle
// band of circular fibers shortens (an explicit lambda ramp on activation plane 4) in a box
// sized around it. Checks what a user gets: the band's lumen narrows, no element inverts, the
// capped cavity volume and the outflow through both open ends balance, every series and CSV is
// written from step 0, and a run stopped at a checkpoint and restarted ends bit for bit where
// the uninterrupted run ends.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "../support.hpp"
#include "libsolver/case/case.hpp"
#include "libfiber/io/fiber_mesh_file.hpp"
#include "libgeom/io/planes_file.hpp"
#include "libsolver/run/simulation.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;
namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / "gisim_structure_run_test";

// Writes the tube (plane 4 on the band 7 < z < 13 mm), its section planes and schedule, and
// returns the case.
nlohmann::json write_tube_case() {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const test::Tube t = test::write_banded_tube((kDir / "tube.vtu").string(), 8);
  test::write_tube_planes((kDir / "planes.json").string(), t);
  std::ofstream(kDir / "activation.json") << R"({"format": "gisim-activation", "version": 1, "planes": [
    {"plane": 4, "law": "ramp", "times": [0.0, 0.02], "lambda": [1.0, 0.7]}]})";
  return nlohmann::json::parse(R"({
    "grid": {"spacing": 0.0015, "margin": 0.006},
    "fluids": {"inside": {"density": 1000, "viscosity": 0.01}, "outside": {"density": 1000, "viscosity": 0.01}},
    "gravity": [0, 0, 0],
    "initial": {"shape": {"type": "half_space", "point": [0, 0, 1], "normal": [0, 0, 1]}},
    "time": {"end": 0.04},
    "level_set": {"reinit_interval": 0},
    "output": {"interval": 0.01, "midplane": {"axis": "y", "position": 0.0}},
    "structure": {"mesh": "tube.vtu", "activation": "activation.json", "sections": "planes.json", "cfl": 0.9}
  })");
}

std::vector<std::vector<double>> read_csv(const fs::path& path, std::vector<std::string>& header) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  header.clear();
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<double> row;
    for (std::string f; std::getline(ls, f, ',');) row.push_back(std::atof(f.c_str()));  // text columns read as 0
    rows.push_back(row);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(StructureRun, ActivatedTubeRunsWritesEverythingAndRestartsBitForBit) {
  const nlohmann::json j = write_tube_case();
  const std::string case_file = (kDir / "case.json").string();
  const Case c = parse_case(j, case_file);
  ASSERT_TRUE(c.structure.has_value());
  // Grid: the tube's bounds (|x|, |y| <= 7 mm, 0 <= z <= 20 mm) plus 6 mm, whole cells.
  EXPECT_EQ(c.flow.grid.n[0], 18);
  EXPECT_EQ(c.flow.grid.n[2], 22);

  RunOptions whole;
  whole.output_directory = (kDir / "whole").string();
  whole.quiet = true;
  const RunSummary s = run_case(c, whole);
  ASSERT_GT(s.steps, 20);

  std::vector<std::string> dh, sh;
  const auto diag = read_csv(kDir / "whole" / "diagnostics.csv", dh);
  const auto sec = read_csv(kDir / "whole" / "sections.csv", sh);
  ASSERT_EQ(diag.size(), std::size_t(s.steps + 1));  // row 0 is the initial state
  ASSERT_EQ(sec.size(), diag.size());
  const std::size_t inverted = column(dh, "inverted_elements"), min_J = column(dh, "min_J");
  for (const auto& r : diag) {
    EXPECT_EQ(r[inverted], 0);
    EXPECT_GT(r[min_J], 0.5);
  }
  // The band narrows; the section 5.5 mm beyond its edge changes far less.
  const std::size_t band = column(sh, "area_4_m2"), away = column(sh, "area_1_m2");
  const double band_change = 1 - sec.back()[band] / sec.front()[band];
  const double away_change = std::abs(1 - sec.back()[away] / sec.front()[away]);
  RecordProperty("band_area_reduction", test::sci(band_change));
  RecordProperty("area_change_5p5mm_away", test::sci(away_change));
  EXPECT_GT(band_change, 0.05);
  EXPECT_LT(away_change, 0.5 * band_change);
  // The fluid the band squeezes out leaves through the ends: volume change + outflow balance
  // within 2% of the change (the lumen radius is 3.3 cells here).
  const std::size_t volume = column(dh, "cavity_volume_m3"), outflow = column(dh, "outflow_m3");
  const double dV = diag.back()[volume] - diag.front()[volume], out = diag.back()[outflow];
  RecordProperty("cavity_volume_change_m3", test::sci(dV));
  RecordProperty("outflow_m3", test::sci(out));
  RecordProperty("balance_relative", test::sci(std::abs(dV + out) / std::abs(dV)));
  EXPECT_LT(dV, 0);
  EXPECT_LT(std::abs(dV + out), 0.02 * std::abs(dV));

  // Energy: the coupling's two sides agree (adjoint spreading and interpolation); the fluid's
  // dKE = (G . U) dt + viscous + advection - projection loss closes to round-off (each term is
  // the discrete one, the trapezoid rule integrates the powers); the structure's
  // dE_el = W_act - (G . U) dt closes to the explicit midpoint predictor's first-order time
  // error (measured: 1.1% of W_act at structure cfl 0.9, 0.54% at 0.45).
  const std::size_t dt_s = column(dh, "dt_s"), ke = column(dh, "kinetic_energy_J"), el = column(dh, "elastic_energy_J"),
                    p_act = column(dh, "activation_power_W"), p_visc = column(dh, "viscous_power_W"),
                    p_adv = column(dh, "advection_power_W"), loss = column(dh, "projection_energy_loss_J"),
                    p_fluid = column(dh, "fluid_force_power_W"), p_struct = column(dh, "structure_force_power_W");
  double work_act = 0, work_coupling = 0, work_visc = 0, work_adv = 0, removed = 0, max_coupling_gap = 0,
         max_coupling = 0;
  for (std::size_t r = 1; r < diag.size(); ++r) {
    const double step = diag[r][dt_s];
    work_act += 0.5 * step * (diag[r][p_act] + diag[r - 1][p_act]);
    work_visc += 0.5 * step * (diag[r][p_visc] + diag[r - 1][p_visc]);
    work_adv += step * diag[r][p_adv];
    work_coupling += step * diag[r][p_struct];
    removed += diag[r][loss];
    max_coupling_gap = std::max(max_coupling_gap, std::abs(diag[r][p_fluid] - diag[r][p_struct]));
    max_coupling = std::max(max_coupling, std::abs(diag[r][p_struct]));
  }
  const double d_el = diag.back()[el] - diag.front()[el], d_ke = diag.back()[ke] - diag.front()[ke];
  const double structure_residual = d_el - (work_act - work_coupling);
  const double fluid_residual = d_ke - (work_coupling + work_visc + work_adv - removed);
  RecordProperty("activation_work_J", test::sci(work_act));
  RecordProperty("structure_budget_residual_relative", test::sci(structure_residual / work_act));
  RecordProperty("fluid_budget_residual_relative", test::sci(fluid_residual / work_coupling));
  RecordProperty("coupling_power_gap_relative", test::sci(max_coupling_gap / max_coupling));
  EXPECT_GT(work_act, 0);  // shortening stretched fibers stores energy
  EXPECT_GT(work_coupling, 0);
  EXPECT_LT(work_visc, 0);
  EXPECT_LT(max_coupling_gap, 1e-8 * max_coupling);
  EXPECT_LT(std::abs(structure_residual), 0.02 * work_act);
  EXPECT_LT(std::abs(fluid_residual), 1e-5 * work_coupling);

  // Between two section planes a < b the volume V_a - V_b (volumes beyond each plane) changes by
  // what flows in through a minus what flows out through b: d(V_a - V_b) = integral of Q_a - Q_b,
  // Q = axial mean velocity times lumen area. The sections sample the velocity on an h/2 lattice
  // and the wall leaks through the kernel, as the cavity balance above (2%).
  for (int a = 1; a <= 3; ++a) {
    const int b = a + 1;
    const std::size_t va = column(sh, "distal_volume_" + std::to_string(a) + "_m3"),
                      vb = column(sh, "distal_volume_" + std::to_string(b) + "_m3"),
                      qa = column(sh, "axial_mean_" + std::to_string(a) + "_m_s"),
                      qb = column(sh, "axial_mean_" + std::to_string(b) + "_m_s"),
                      aa = column(sh, "area_" + std::to_string(a) + "_m2"),
                      ab = column(sh, "area_" + std::to_string(b) + "_m2");
    double inflow = 0;
    for (std::size_t r = 1; r < sec.size(); ++r) {
      auto net = [&](std::size_t row) { return sec[row][qa] * sec[row][aa] - sec[row][qb] * sec[row][ab]; };
      inflow += 0.5 * diag[r][dt_s] * (net(r) + net(r - 1));
    }
    const double change = (sec.back()[va] - sec.back()[vb]) - (sec.front()[va] - sec.front()[vb]);
    RecordProperty("between_planes_" + std::to_string(a) + "_" + std::to_string(b) + "_relative",
                   test::sci(std::abs(change - inflow) / std::abs(change)));
    EXPECT_LT(change, 0) << "planes " << a << "-" << b;  // the contracting band draws the lumen in
    EXPECT_LT(std::abs(change - inflow), 0.02 * std::abs(change)) << "planes " << a << "-" << b;
  }

  for (const char* f : {"structure.pvd", "fields.pvd", "run.pvd", "midplane_frames.csv", "run_summary.json",
                        "checkpoint.json", "structure_000000.vtu"})
    EXPECT_TRUE(fs::exists(kDir / "whole" / f)) << f;
  EXPECT_NE(bytes(kDir / "whole" / "run.pvd").find("part=\"1\" file=\"structure_"), std::string::npos);
  EXPECT_FALSE(fs::exists(kDir / "whole" / "surface.pvd"));  // one fluid: no interface to draw

  // Stop at a checkpoint part way, restart, and compare the final states bit for bit.
  Case first_part = c;
  first_part.max_steps = s.steps / 2;
  RunOptions split = whole;
  split.output_directory = (kDir / "split").string();
  run_case(first_part, split);
  split.restart_file = (kDir / "split").string();
  run_case(c, split);
  const CheckpointSet ends = read_checkpoint_set((kDir / "whole").string());
  ASSERT_EQ(ends.parts.size(), 2u);
  EXPECT_EQ(bytes(kDir / "whole" / "checkpoint.json"), bytes(kDir / "split" / "checkpoint.json"));
  for (const CheckpointPart& p : ends.parts) EXPECT_EQ(bytes(kDir / "whole" / p.file), bytes(kDir / "split" / p.file));
  std::vector<std::string> h2;
  const auto diag2 = read_csv(kDir / "split" / "diagnostics.csv", h2);
  ASSERT_EQ(diag2.size(), diag.size());
  EXPECT_EQ(diag2.back()[outflow], diag.back()[outflow]);
}
