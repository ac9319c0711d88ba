// The data behind the peristalsis pictures: the activation schedule sampled as a table (the
// solver's own lambda(t)) and the wall's boundary triangles read back from a structure frame
// written by the run's writer, with the frame treated as untrusted input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "../bad_inputs.hpp"
#include "libgeom/core/json_reader.hpp"
#include "libsolver/io/schedule_table.hpp"
#include "libsolver/io/wall_view.hpp"
#include "libsolver/structure/structure_output.hpp"

using namespace gisim;
using namespace gisim::solver;
namespace fs = std::filesystem;

namespace {

const std::string kGisim = std::string(GISIM_TOOLS_DIR) + "/gisim";

struct TempDir {
  fs::path dir;
  explicit TempDir(const std::string& name)
      : dir(fs::temp_directory_path() / ("gisim_test_pictures_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
};

std::vector<std::vector<std::string>> read_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

// Two tets sharing the face (1, 2, 3): 5 nodes, 4 + 4 - 2 = 6 boundary faces, three of each.
struct TwoTets {
  geom::TetMesh mesh;
  geom::Points3 positions, velocities;
  Eigen::VectorXd lambda, J, stretch;
  Eigen::VectorXi plane;
  TwoTets() {
    mesh.nodes.resize(5, 3);
    mesh.nodes << 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0.01, 0.01, 0.01;
    mesh.tets.resize(2, 4);
    mesh.tets << 0, 1, 2, 3, 4, 1, 3, 2;
    mesh.tet_region.setZero(2);
    mesh.region_names = {"CM"};
    // Deformed: a shift and a shear, so that positions are not the reference ones.
    positions = mesh.nodes;
    for (Eigen::Index i = 0; i < positions.rows(); ++i) {
      positions(i, 0) += 0.002 + 0.3 * mesh.nodes(i, 2);
      positions(i, 2) -= 0.001;
    }
    velocities.setZero(5, 3);
    lambda.resize(2);
    lambda << 0.6, 0.9;
    J.setOnes(2);
    stretch.setOnes(2);
    plane.resize(2);
    plane << 5, 6;
  }
  void write(const std::string& path, double time) const {
    StructureFrame f;
    f.time = time;
    f.reference = &mesh;
    f.positions = &positions;
    f.velocities = &velocities;
    f.lambda = &lambda;
    f.J = &J;
    f.fiber_stretch = &stretch;
    f.activation_plane = &plane;
    write_structure_vtu(path, f, geom::VtkCompression::ZLib);
  }
};

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return "no error";
}

}  // namespace

TEST(ScheduleTable, ColumnsAreThePlanesAndValuesAreTheSchedules) {
  const ActivationSchedule s = ActivationSchedule::load(std::string(GISIM_DATA_DIR) + "/activation_table2.json");
  std::ostringstream out;
  write_schedule_csv(out, s, ScheduleSampling{0, 4, 0.005});
  const auto rows = read_csv(out.str());
  ASSERT_EQ(rows.size(), 802u);  // header + t = 0, 0.005, ..., 4.0
  ASSERT_EQ(rows[0].size(), 15u);
  EXPECT_EQ(rows[0][0], "t_s");
  for (int p = 1; p <= 14; ++p) EXPECT_EQ(rows[0][std::size_t(p)], "lambda_" + std::to_string(p));
  EXPECT_EQ(rows.back()[0], "4");  // the last time from the index, not 800 summed steps
  double worst = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), 15u);
    const double t = std::stod(rows[r][0]);
    EXPECT_NEAR(t, 0.005 * double(r - 1), 1e-12);
    for (int p = 1; p <= 14; ++p)
      worst = std::max(worst, std::abs(std::stod(rows[r][std::size_t(p)]) - s.rest_length(p, t)));
  }
  EXPECT_LT(worst, 1e-9);  // 10 significant digits of values <= 1
  // Window reading: plane 5 (t_a = 1.25, t_b = 1.75, r_max = 0.3) peaks at t_avg = 1.5 s.
  EXPECT_EQ(rows[1 + 300][0], "1.5");
  EXPECT_NEAR(std::stod(rows[1 + 300][5]), 0.7, 1e-9);
  EXPECT_NEAR(std::stod(rows[1 + 250][5]), 1 - 0.01 * 0.3, 1e-9);  // r(t_a) = 0.01 r_max
}

TEST(ScheduleTable, RefusesBadSampling) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(input_error([] { ScheduleSampling{0, 4, 0}.rows(); }), "option '--step' = 0: a finite time > 0 [s]");
  EXPECT_EQ(input_error([] { ScheduleSampling{2, 1, 0.1}.rows(); }), "option '--to' = 1: a finite time >= --from [s]");
  EXPECT_EQ(input_error([&] { ScheduleSampling{-inf, 1, 0.1}.rows(); }), "option '--from' = -inf: a finite time [s]");
  EXPECT_NE(input_error([] { ScheduleSampling{0, 4, 1e-9}.rows(); }).find("at most 10^7 rows"), std::string::npos);
  EXPECT_EQ(ScheduleSampling({1, 1, 0.1}).rows(), 1);
  EXPECT_EQ(ScheduleSampling({0, 0.3, 0.1}).rows(), 4);  // 0.3 / 0.1 = 2.9999999999999996
}

TEST(WallView, BoundaryTrianglesOfAWrittenFrameCarryTheirTetsLambda) {
  const TempDir d("read");
  const TwoTets t;
  const std::string path = (d.dir / "structure_000007.vtu").string();
  t.write(path, 1.25);
  const WallView v = read_wall_view(path, "lambda");
  EXPECT_EQ(v.time, 1.25);
  EXPECT_EQ(v.field, "lambda");
  ASSERT_EQ(v.points.rows(), 5);
  EXPECT_EQ((v.points - t.positions).cwiseAbs().maxCoeff(), 0.0);  // Float64 round trip, bit for bit
  ASSERT_EQ(v.faces.size(), 6u);
  ASSERT_EQ(v.value.size(), 6);
  std::map<int, int> per_tet;
  for (std::size_t f = 0; f < v.faces.size(); ++f) {
    const int tet = v.faces[f].tet;
    ++per_tet[tet];
    EXPECT_EQ(v.value(Eigen::Index(f)), t.lambda(tet));
    // Outward on the deformed positions: the tet's centroid lies behind the face.
    const auto& n = v.faces[f].nodes;
    const Eigen::Vector3d a = v.points.row(n[0]), b = v.points.row(n[1]), c = v.points.row(n[2]);
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) centroid += v.points.row(t.mesh.tets(tet, k)).transpose() / 4;
    EXPECT_LT((b - a).cross(c - a).dot(centroid - a), 0) << "face " << f;
  }
  EXPECT_EQ(per_tet[0], 3);
  EXPECT_EQ(per_tet[1], 3);

  const WallView j = read_wall_view(path, "J");
  EXPECT_EQ(j.value, Eigen::VectorXd::Ones(6));

  // The .dat: 4 corner lines per triangle with the triangle's value, blocks for pm3d.
  const std::string dat = (d.dir / "wall.dat").string();
  write_wall_view_dat(dat, v, path);
  std::ifstream in(dat);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_GE(lines.size(), 5u);
  EXPECT_EQ(lines[1], "# time_s 1.25");
  EXPECT_EQ(lines[3], "# triangles 6");
  std::size_t data = 0, blank = 0;
  std::map<double, int> values;
  for (std::size_t i = 5; i < lines.size(); ++i) {
    if (lines[i].empty()) {
      ++blank;
      continue;
    }
    double x, y, z, value;
    std::istringstream l(lines[i]);
    ASSERT_TRUE(l >> x >> y >> z >> value) << lines[i];
    ++data;
    ++values[value];
  }
  EXPECT_EQ(data, 6u * 4u);
  EXPECT_EQ(blank, 6u * 3u);
  EXPECT_EQ(values[0.6], 12);
  EXPECT_EQ(values[0.9], 12);
}

TEST(WallView, NearestFrameOfThePvd) {
  const TempDir d("pvd");
  auto write_pvd = [&](const std::string& body) {
    std::ofstream((d.dir / "structure.pvd").string())
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n"
        << body << "  </Collection>\n</VTKFile>\n";
  };
  write_pvd(
      "    <DataSet timestep=\"0\" part=\"0\" file=\"structure_000000.vtu\"/>\n"
      "    <DataSet timestep=\"0.25012\" part=\"0\" file=\"structure_000266.vtu\"/>\n"
      "    <DataSet timestep=\"0.5\" part=\"0\" file=\"structure_000534.vtu\"/>\n");
  const std::string run = d.dir.string();
  EXPECT_EQ(nearest_structure_frame(run, 0.3).path, (d.dir / "structure_000266.vtu").string());
  EXPECT_EQ(nearest_structure_frame(run, 0.3).time, 0.25012);
  EXPECT_EQ(nearest_structure_frame(run, 9).path, (d.dir / "structure_000534.vtu").string());
  EXPECT_EQ(nearest_structure_frame(run, -1).time, 0.0);
  const std::string pvd = (d.dir / "structure.pvd").string();
  // Entries on one line count too.
  write_pvd("<DataSet timestep=\"1\" file=\"a.vtu\"/><DataSet timestep=\"2\" file=\"b.vtu\"/>\n");
  EXPECT_EQ(nearest_structure_frame(run, 1.9).path, (d.dir / "b.vtu").string());
  write_pvd("    <DataSet timestep=\"nan\" part=\"0\" file=\"a.vtu\"/>\n");
  EXPECT_EQ(input_error([&] { nearest_structure_frame(run, 0); }),
            pvd + ": line 4: timestep \"nan\" is not a finite number");
  write_pvd("    <DataSet timestep=\"1\" part=\"0\" file=\"../../etc/a.vtu\"/>\n");
  EXPECT_EQ(input_error([&] { nearest_structure_frame(run, 0); }),
            pvd + ": line 4: file \"../../etc/a.vtu\" is not a file name in the run folder");
  write_pvd("    <DataSet part=\"0\" file=\"a.vtu\"/>\n");
  EXPECT_EQ(input_error([&] { nearest_structure_frame(run, 0); }),
            pvd + ": line 4: a DataSet needs timestep=\"...\" and file=\"...\"");
  // A megabyte-long line is parsed, not a stack overflow.
  write_pvd("<DataSet timestep=\"0.5\" comment=\"" + std::string(1 << 20, 'x') + "\" file=\"c.vtu\"/>\n");
  EXPECT_EQ(nearest_structure_frame(run, 0).path, (d.dir / "c.vtu").string());
  write_pvd("");
  EXPECT_EQ(input_error([&] { nearest_structure_frame(run, 0); }), pvd + ": lists no structure frame");
}

TEST(WallView, UntrustedFramesGiveOneLineInputErrors) {
  const TempDir d("bad");
  const std::string path = (d.dir / "frame.vtu").string();
  auto expect_error = [&](const std::string& row, const std::string& what) {
    const std::string m = input_error([&] { read_wall_view(path, "lambda"); });
    EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << row << ": " << m;
    EXPECT_NE(m.find(what), std::string::npos) << row << ": '" << what << "' missing in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << row << ": " << m;
  };
  {
    TwoTets t;
    t.lambda(1) = std::numeric_limits<double>::quiet_NaN();
    t.write(path, 0);
    expect_error("NaN lambda", "cell array 'lambda' [1] = nan: a finite number");
  }
  {
    TwoTets t;
    t.positions(3, 1) = std::numeric_limits<double>::infinity();
    t.write(path, 0);
    expect_error("infinite point", "point 3 has a non-finite coordinate inf");
  }
  {
    TwoTets t;
    t.write(path, std::numeric_limits<double>::quiet_NaN());
    expect_error("NaN time", "field data 'TimeValue' = nan: a finite time [s]");
  }
  TwoTets().write(path, 0);
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto rewrite = [&](const std::string& content) { std::ofstream(path, std::ios::binary) << content; };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = text;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
  };
  rewrite(text.substr(0, text.size() / 2));
  expect_error("truncated", "");
  rewrite(replaced("Name=\"J\"", "Name=\"lambda\""));
  expect_error("two arrays of one name", "two arrays named 'lambda' in one CellData");
  rewrite(replaced("Name=\"lambda\"", "Name=\"lambda_renamed\""));
  expect_error("no lambda", "no cell array 'lambda'");
  rewrite(replaced("NumberOfCells=\"2\"", "NumberOfCells=\"999999999999\""));
  expect_error("huge count", "Piece NumberOfCells = 999999999999: allowed 1..100000000");
  {
    std::string s = replaced("<PointData>", "<PointDatum>");
    rewrite(s.replace(s.find("</PointData>"), 12, "</PointDatum>"));
  }
  expect_error("no PointData", "the piece needs PointData and CellData elements");
  rewrite("not xml at all");
  expect_error("not XML", "not a valid VTK XML file");
  fs::remove(path);
  expect_error("missing", "file does not exist or is not a regular file");
}

TEST(WallView, GisimCommandsExitWithOneLineErrors) {
  const TempDir d("cli");
  const std::string scratch = (d.dir / "stderr").string();
  {
    const test::ToolRun r =
        test::run_tool(kGisim + " schedule " + GISIM_DATA_DIR + "/activation_table2.json --step -1", scratch);
    EXPECT_EQ(test::one_line_error(r, "negative step"), "option '--step' = -1: a finite time > 0 [s]");
  }
  {
    const test::ToolRun r = test::run_tool(
        kGisim + " wall-view " + d.dir.string() + " --time 1 --out " + (d.dir / "w.dat").string(), scratch);
    EXPECT_EQ(
        test::one_line_error(r, "no pvd"),
        (d.dir / "structure.pvd").string() + ": cannot read the file (a run writes it with its first structure frame)");
  }
  TwoTets().write((d.dir / "structure_000000.vtu").string(), 0.5);
  std::ofstream((d.dir / "structure.pvd").string())
      << "<DataSet timestep=\"0.5\" part=\"0\" file=\"structure_000000.vtu\"/>\n";
  const test::ToolRun ok = test::run_tool(
      kGisim + " wall-view " + d.dir.string() + " --time 1 --out " + (d.dir / "w.dat").string(), scratch);
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(fs::is_regular_file(d.dir / "w.dat"));
}
