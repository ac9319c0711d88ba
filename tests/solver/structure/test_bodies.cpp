// Two immersed bodies in one run, through the library's run API (Simulation): two open tubes
// whose middle bands of circular fibers shorten, side by side in x, one the other turned half
// a turn about the z axis (an exact, orientation-keeping symmetry of the mesh, its
// interaction-point lattice and the grid). Both spread into the one fluid step, so the run must
// keep the symmetry to round-off; each tube must narrow and balance its cavity volume change
// against its outflow as a single tube does (test_run); every body's files are written, and a
// run stopped at a checkpoint and restarted ends bit for bit where the uninterrupted run ends.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "libfiber/io/fiber_mesh_file.hpp"
#include "libgeom/io/planes_file.hpp"
#include "libsolver/case/case.hpp"
#include "libsolver/io/diagnostics_columns.hpp"
#include "libsolver/run/immersed_structure.hpp"
#include "libsolver/run/simulation.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;
namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / "gisim_two_bodies_test";
constexpr double kOffset = 0.0105;  // tube axis at x = +-10.5 mm (7 cells of 1.5 mm)

// The tube of test_run, its axis moved to x = sign * kOffset; sign -1 is the half turn of the
// sign +1 tube about the z axis (x, y -> -x, -y), node for node.
void write_tube(const std::string& name, double sign) {
  const test::Tube t = test::write_banded_tube((kDir / (name + ".vtu")).string(), 8, kOffset, sign);
  test::write_tube_planes((kDir / (name + "_planes.json")).string(), t, kOffset, sign);
}

Case two_tube_case() {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  write_tube("tube_a", 1);
  write_tube("tube_b", -1);
  std::ofstream(kDir / "activation.json") << R"({"format": "gisim-activation", "version": 1, "planes": [
    {"plane": 4, "law": "ramp", "times": [0.0, 0.02], "lambda": [1.0, 0.7]}]})";
  // x, y symmetric about 0 (x = 0 and y = 0 are face planes); 6 mm beyond the tubes.
  const nlohmann::json j = nlohmann::json::parse(R"({
    "grid": {"cells": [32, 18, 22], "lower": [-0.024, -0.0135, -0.006], "upper": [0.024, 0.0135, 0.027]},
    "fluids": {"inside": {"density": 1000, "viscosity": 0.01}, "outside": {"density": 1000, "viscosity": 0.01}},
    "gravity": [0, 0, 0],
    "initial": {"shape": {"type": "half_space", "point": [0, 0, 1], "normal": [0, 0, 1]}},
    "time": {"end": 0.04},
    "level_set": {"reinit_interval": 0},
    "output": {"interval": 0.02, "midplane": {"axis": "y", "position": 0.0}},
    "structure": {"mesh": "tube_a.vtu", "activation": "activation.json", "sections": "tube_a_planes.json", "cfl": 0.9}
  })");
  return parse_case(j, (kDir / "case.json").string());
}

// The second tube: the case's structure settings with its own mesh and planes.
std::unique_ptr<ImmersedBody> second_tube(const Case& c, FlowSolver& fluid) {
  StructureSettings s = *c.structure;
  s.mesh = (kDir / "tube_b.vtu").string();
  s.sections = (kDir / "tube_b_planes.json").string();
  return std::make_unique<ImmersedStructure>(s, fluid, "tube_b");
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<double> column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    std::vector<double> v;
    if (it == header.end()) return v;
    for (const auto& r : rows) v.push_back(r[std::size_t(it - header.begin())]);
    return v;
  }
};

Csv read_csv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) csv.header.push_back(f);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<double> row;
    for (std::string f; std::getline(ls, f, ',');) row.push_back(std::atof(f.c_str()));
    csv.rows.push_back(row);
  }
  return csv;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(TwoBodies, HalfTurnSymmetricPairNarrowsBalancesAndRestartsBitForBit) {
  const Case c = two_tube_case();
  RunOptions whole;
  whole.output_directory = (kDir / "whole").string();
  whole.quiet = true;
  Simulation sim(c, whole);
  sim.add_body(second_tube(c, sim.fluid()));
  ASSERT_EQ(sim.bodies().size(), 2u);
  EXPECT_THROW(sim.add_body(second_tube(c, sim.fluid())), std::invalid_argument);  // names are unique
  const geom::Points3 reference = sim.bodies()[0]->positions();
  const RunSummary s = sim.run();
  ASSERT_GT(s.steps, 20);
  EXPECT_EQ(s.structure_nodes, 2 * sim.bodies()[0]->node_count());

  // Symmetry: tube b's nodes are tube a's turned half a turn, to round-off.
  const geom::Points3& xa = sim.bodies()[0]->positions();
  const geom::Points3& xb = sim.bodies()[1]->positions();
  geom::Points3 turned = xa;
  turned.leftCols(2) *= -1;
  const double asymmetry = (xb - turned).cwiseAbs().maxCoeff();
  const double displacement = (xa - reference).cwiseAbs().maxCoeff();
  RecordProperty("max_node_displacement_m", test::sci(displacement));
  RecordProperty("max_asymmetry_m", test::sci(asymmetry));
  std::printf("two tubes: max displacement %.3e m, max asymmetry %.3e m (%.2e of it)\n", displacement, asymmetry,
              asymmetry / displacement);
  EXPECT_GT(displacement, 1e-4);
  EXPECT_LT(asymmetry, 1e-9 * displacement);

  // Each tube as a single tube: the band narrows, the 5.5 mm-away section far less, and the
  // cavity volume change balances the outflow through the open ends within 2%.
  const Csv diag = read_csv(kDir / "whole" / "diagnostics.csv");
  ASSERT_EQ(diag.rows.size(), std::size_t(s.steps + 1));
  for (const std::string prefix : {"", "tube_b_"}) {
    const std::string sections = prefix + "sections.csv";
    const Csv sec = read_csv(kDir / "whole" / sections);
    ASSERT_EQ(sec.rows.size(), diag.rows.size()) << sections;
    const auto band = sec.column(columns::section_area(4)), away = sec.column(columns::section_area(1));
    const double band_change = 1 - band.back() / band.front(), away_change = std::abs(1 - away.back() / away.front());
    EXPECT_GT(band_change, 0.05) << prefix;
    EXPECT_LT(away_change, 0.5 * band_change) << prefix;
    const auto volume = diag.column(prefix + columns::cavity_volume.name),
               out = diag.column(prefix + columns::outflow.name);
    const double dV = volume.back() - volume.front();
    RecordProperty(prefix + "band_area_reduction", test::sci(band_change));
    RecordProperty(prefix + "balance_relative", test::sci(std::abs(dV + out.back()) / std::abs(dV)));
    EXPECT_LT(dV, 0) << prefix;
    EXPECT_LT(std::abs(dV + out.back()), 0.02 * std::abs(dV)) << prefix;
    for (double j : diag.column(prefix + columns::min_J.name)) EXPECT_GT(j, 0.5) << prefix;
  }
  // The pair's diagnostics agree to round-off.
  const auto va = diag.column(columns::cavity_volume.name),
             vb = diag.column(std::string("tube_b_") + columns::cavity_volume.name);
  for (std::size_t r = 0; r < va.size(); ++r) EXPECT_NEAR(va[r], vb[r], 1e-9 * va[0]) << "row " << r;

  for (const char* f : {"structure.pvd", "tube_b.pvd", "structure_000000.vtu", "tube_b_000000.vtu", "run.pvd",
                        "checkpoint.json", "run_summary.json"})
    EXPECT_TRUE(fs::exists(kDir / "whole" / f)) << f;
  // The mid-plane frame outlines both tubes: wall cuts on both sides of x = 0.
  {
    std::ifstream frame(kDir / "whole" / "midplane_000000.dat");
    int left = 0, right = 0;
    for (std::string line; std::getline(frame, line);) {
      std::istringstream ls(line);
      std::vector<double> v;
      for (double x; ls >> x;) v.push_back(x);
      if (v.size() == 2) (v[0] < 0 ? left : right) += 1;  // outline points; velocity rows have 5
    }
    EXPECT_GT(left, 10);
    EXPECT_EQ(left, right);
  }
  const std::string run_pvd = bytes(kDir / "whole" / "run.pvd");
  EXPECT_NE(run_pvd.find("part=\"1\" file=\"structure_"), std::string::npos);
  EXPECT_NE(run_pvd.find("part=\"2\" file=\"tube_b_"), std::string::npos);

  // Stop half way, restart both bodies from their checkpoints, compare bit for bit.
  Case first_part = c;
  first_part.max_steps = s.steps / 2;
  RunOptions split = whole;
  split.output_directory = (kDir / "split").string();
  {
    Simulation a(first_part, split);
    a.add_body(second_tube(first_part, a.fluid()));
    a.run();
  }
  split.restart_file = (kDir / "split" / "checkpoint.json").string();
  {
    Simulation b(c, split);
    b.add_body(second_tube(c, b.fluid()));
    b.run();
  }
  const CheckpointSet ends = read_checkpoint_set((kDir / "whole").string());
  ASSERT_EQ(ends.parts.size(), 3u);  // structure, tube_b, fluid
  EXPECT_EQ(bytes(kDir / "whole" / "checkpoint.json"), bytes(kDir / "split" / "checkpoint.json"));
  for (const CheckpointPart& p : ends.parts)
    EXPECT_EQ(bytes(kDir / "whole" / p.file), bytes(kDir / "split" / p.file)) << p.file;
  EXPECT_EQ(read_csv(kDir / "split" / "diagnostics.csv").rows.size(), diag.rows.size());
}
