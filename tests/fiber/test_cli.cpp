// fiber-assign end to end: the files it writes and what they hold, and for each kind of bad
// input a one-line error naming the problem, exit status 1 and nothing written.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analytic_meshes.hpp"
#include "libgeom/io/vtu_io.hpp"

namespace gisim::fiber::test {
namespace {

namespace fs = std::filesystem;

struct CliResult {
  int status = -1;
  std::string err;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs fiber-assign --quiet with `args`; stderr is captured.
CliResult fiber_assign(const std::string& args, const std::string& tag) {
  const std::string err = work_dir() + "/" + tag + ".stderr";
  const std::string cmd = std::string(GISIM_TOOLS_DIR) + "/fiber-assign --quiet " + args + " 2> " + err;
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_text(err)};
}

std::string fresh_out(const std::string& tag) {
  const std::string out = work_dir() + "/out_" + tag;
  fs::remove_all(out);
  return out;
}

std::string standard_args(const MeshFiles& f, const std::string& out) {
  return "--mesh " + f.mesh + " --planes " + f.planes + " --params " + default_params() + " --guide-curves " +
         f.guide_curves + " --out " + out;
}

bool nothing_written(const std::string& out) { return !fs::exists(out) || fs::is_empty(out); }

// The error contract: status 1, exactly one line, naming `what`.
void expect_one_line_error(const CliResult& r, const std::string& what) {
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << "stderr: " << r.err;
}

// A copy of a JSON file with one change applied.
template <class Change>
std::string edited_copy(const std::string& from, const std::string& tag, Change change) {
  std::ifstream in(from);
  nlohmann::json j = nlohmann::json::parse(in);
  change(j);
  const std::string to = work_dir() + "/" + tag + ".json";
  std::ofstream(to) << j.dump(1);
  return to;
}

TEST(Cli, WritesTheFieldsTheSolverReadsAndAReport) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  const std::string out = fresh_out("ok");
  const CliResult r = fiber_assign(standard_args(f, out) + " --glyphs --threads 2", "ok");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "--quiet must silence progress: " << r.err;
  for (const char* name : {"stomach_fibers.vtu", "stomach_fibers_report.json", "stomach_fibers_lines.vtp",
                           "stomach_fibers_guide_curves.vtp"})
    EXPECT_TRUE(fs::is_regular_file(out + "/" + name)) << name;

  geom::CellFields fields;
  const geom::TetMesh mesh = geom::read_vtu(out + "/stomach_fibers.vtu", fields);
  const long m = mesh.tets.rows();
  ASSERT_NE(fields.find_real("fiber"), nullptr);
  EXPECT_EQ(fields.find_real("fiber")->cols(), 3);
  ASSERT_NE(fields.find_int("fiber_kind"), nullptr);
  ASSERT_NE(fields.find_int("activation_plane"), nullptr);
  ASSERT_NE(fields.find_real("plane_distance"), nullptr);
  ASSERT_NE(fields.find_real("arc_length"), nullptr);
  const int cm = mesh.region_index("CM"), lm = mesh.region_index("LM");
  ASSERT_GE(cm, 0);
  ASSERT_GE(lm, 0);
  for (long e = 0; e < m; ++e) {
    const int kind = (*fields.find_int("fiber_kind"))(e);
    ASSERT_EQ(kind, mesh.tet_region(e) == cm ? 1 : 2) << "element " << e;
    ASSERT_NEAR(fields.find_real("fiber")->row(e).norm(), 1.0, 1e-12);
    ASSERT_GE((*fields.find_int("activation_plane"))(e), 0);
    ASSERT_LE((*fields.find_int("activation_plane"))(e), 14);
  }

  std::ifstream in(out + "/stomach_fibers_report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report.at("format"), "gisim-fiber-report");
  // Reading the mesh initialises Gmsh, which resets OpenMP to one thread unless undone.
  EXPECT_EQ(report.at("threads").get<int>(), 2);
  EXPECT_EQ(report.at("elements").get<long>(), m);
  EXPECT_EQ(report.at("activation").at("elements_in_two_bands").get<long>(), 0);
  EXPECT_EQ(report.at("activation").at("planes").size(), 14u);
  for (const auto& layer : report.at("layers")) {
    EXPECT_EQ(layer.at("with_fiber"), layer.at("elements")) << layer.at("name");
    EXPECT_LT(layer.at("neighbour_angle").at("p95_deg").get<double>(), 10.0) << layer.at("name");
  }
}

TEST(Cli, MeshWithoutTheLongitudinalLayerIsRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{}, false);
  const std::string out = fresh_out("missing_layer");
  const CliResult r = fiber_assign(standard_args(f, out), "missing_layer");
  expect_one_line_error(r, "layer 'LM' is missing");
  EXPECT_NE(r.err.find(f.mesh), std::string::npos) << "the message names the mesh: " << r.err;
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, MeshWithoutASurfaceALayerRuleNeedsIsRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  const std::string params = edited_copy(default_params(), "params_lumen", [](nlohmann::json& j) {
    j["layers"]["CM"]["surfaces"] = {"lumen", "CM_LM_interface"};
  });
  const std::string out = fresh_out("params_lumen");
  const CliResult r = fiber_assign("--mesh " + f.mesh + " --planes " + f.planes + " --params " + params +
                                       " --guide-curves " + f.guide_curves + " --out " + out,
                                   "params_lumen");
  expect_one_line_error(r, "surface 'lumen' (needed by layer 'CM'");
  EXPECT_NE(r.err.find("its surfaces are: "), std::string::npos) << r.err;
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, PlanesFileOfAnotherMeshIsRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  // The whole planes file moved 1 m along x: consistent in itself, but not with the mesh.
  MeshFiles moved = f;
  moved.planes = edited_copy(f.planes, "planes_moved", [](nlohmann::json& j) {
    for (auto& s : j["centerline"]["samples"]) s["point"][0] = s["point"][0].get<double>() + 1.0;
    for (auto& p : j["planes"]) p["origin"][0] = p["origin"][0].get<double>() + 1.0;
  });
  const std::string out = fresh_out("planes_moved");
  const CliResult r = fiber_assign(standard_args(moved, out), "planes_moved");
  expect_one_line_error(r, "field 'planes[0].origin'");
  EXPECT_NE(r.err.find("bounding box"), std::string::npos) << r.err;
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, PlaneOffTheCenterlineIsRejectedNamingTheField) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  MeshFiles bad = f;
  bad.planes = edited_copy(f.planes, "planes_off_centerline", [](nlohmann::json& j) {
    j["planes"][4]["origin"] = {0.01, 0.0, 0.03};
  });
  const std::string out = fresh_out("planes_off_centerline");
  const CliResult r = fiber_assign(standard_args(bad, out), "planes_off_centerline");
  expect_one_line_error(r, "field 'planes[4].origin' = [0.01,0.0,0.03]");
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, UnknownKeyInThePlanesFileIsRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  MeshFiles bad = f;
  bad.planes = edited_copy(f.planes, "planes_unknown_key", [](nlohmann::json& j) { j["planes"][2]["colour"] = "red"; });
  const std::string out = fresh_out("planes_unknown_key");
  const CliResult r = fiber_assign(standard_args(bad, out), "planes_unknown_key");
  expect_one_line_error(r, "field 'planes[2].colour' = \"red\": unknown key");
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, NonUnitPlaneNormalIsRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  MeshFiles bad = f;
  bad.planes = edited_copy(f.planes, "planes_normal", [](nlohmann::json& j) { j["planes"][0]["normal"] = {0, 0, 2}; });
  const std::string out = fresh_out("planes_normal");
  const CliResult r = fiber_assign(standard_args(bad, out), "planes_normal");
  expect_one_line_error(r, "field 'planes[0].normal' = [0,0,2]: must be a unit vector");
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, GuideCurvePointFarFromTheSurfaceIsRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  MeshFiles bad = f;
  bad.guide_curves = edited_copy(f.guide_curves, "curve_far_point", [](nlohmann::json& j) {
    j["curves"][1]["control_points"][3] = {{"point", {0.5, 0.0, 0.05}}};
  });
  const std::string out = fresh_out("curve_far_point");
  const CliResult r = fiber_assign(standard_args(bad, out), "curve_far_point");
  expect_one_line_error(r, "field 'curves[1].control_points[3].point' lies 0.473");
  // 0.189 of the tube's outer radius, 27 mm less the facets' sagitta.
  EXPECT_NE(r.err.find("allowed at most 0.0051"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" m (guide_curves.max_control_point_offset_factor x the widest section's outer half-width)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, GuideCurveThroughAPlaneThatDoesNotExistIsRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  MeshFiles bad = f;
  bad.guide_curves = edited_copy(f.guide_curves, "curve_plane_20",
                                 [](nlohmann::json& j) { j["curves"][0]["control_points"][2]["plane"] = 20; });
  const std::string out = fresh_out("curve_plane_20");
  const CliResult r = fiber_assign(standard_args(bad, out), "curve_plane_20");
  expect_one_line_error(r, "field 'curves[0].control_points[2].plane' = 20: allowed 1..14");
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, GuideCurvesThatLeaveTheLayerUncoveredAreRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  MeshFiles bad = f;
  // Two curves on one side of the tube: the far side of the LM is about 2 radii (0.05 m) away.
  bad.guide_curves = work_dir() + "/curves_one_side.json";
  write_guide_curves(bad.guide_curves, 2, 0.0, 20.0);
  const std::string out = fresh_out("curves_one_side");
  const CliResult r = fiber_assign(standard_args(bad, out), "curves_one_side");
  expect_one_line_error(r, "the guide curves do not cover layer 'LM'");
  // 0.755 of the tube's outer radius, 27 mm less the facets' sagitta.
  EXPECT_NE(r.err.find("allowed 0.0203"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" m (" + default_params() + " field 'guide_curves.max_element_distance_factor' = 0.755 x the " +
                       "outer half-width 0.02"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(" m of the widest plane 1 of " + f.planes + ")"), std::string::npos) << r.err;
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, OverlappingActivationBandsAreRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  // Planes are L / 15 = 6.7 mm apart: half-widths above 3.3 mm overlap.
  const std::string params = edited_copy(default_params(), "params_wide_bands",
                                         [](nlohmann::json& j) { j["activation"]["band_half_width"] = 0.004; });
  const std::string out = fresh_out("wide_bands");
  const CliResult r = fiber_assign("--mesh " + f.mesh + " --planes " + f.planes + " --params " + params +
                                       " --guide-curves " + f.guide_curves + " --out " + out,
                                   "wide_bands");
  expect_one_line_error(r, "field 'activation.band_half_width' = 0.004: the bands of planes");
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, UnknownParameterIsRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  const std::string params = edited_copy(default_params(), "params_typo",
                                         [](nlohmann::json& j) { j["activation"]["band_halfwidth"] = 0.002; });
  const std::string out = fresh_out("params_typo");
  const CliResult r = fiber_assign("--mesh " + f.mesh + " --planes " + f.planes + " --params " + params +
                                       " --guide-curves " + f.guide_curves + " --out " + out,
                                   "params_typo");
  expect_one_line_error(
      r,
      "field 'activation.band_halfwidth' = 0.002: unknown key; allowed here: band_half_width, layers, section_margin");
  EXPECT_TRUE(nothing_written(out));
}

TEST(Cli, NameMustBeAPlainFileName) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  for (const std::string name : {"../../x", "a/b", ".", "..", ""}) {
    const std::string out = fresh_out("bad_name");
    const CliResult r = fiber_assign(standard_args(f, out) + " --name '" + name + "'", "bad_name");
    expect_one_line_error(r, "--name '" + name + "': must be a plain file name (not empty, no '/', not '.' or '..')");
    EXPECT_TRUE(nothing_written(out)) << name;
  }
  EXPECT_FALSE(fs::exists(fs::path(work_dir()).parent_path() / "x.vtu"));
}

TEST(Cli, CommandLineErrorsExit1AndHelpExits0) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  const std::string out = fresh_out("bad_args");
  for (const std::string args : {" --threads -1", " --glyph-length 0", " --no-such-option", ""}) {
    const std::string line = args.empty() ? "--out " + out : standard_args(f, out) + args;
    EXPECT_EQ(fiber_assign(line, "bad_args").status, 1) << args;
  }
  EXPECT_EQ(fiber_assign("--help", "help").status, 0);
  EXPECT_TRUE(nothing_written(out));
}

// Planes moved sideways: half a millimetre is drawing error, 5 mm (more than the 3.5 mm layer)
// is another cavity position, refused by the centre-of-section check (allowed 2 mm + half the
// ~2.5 mm facets here).
TEST(Cli, PlanesShiftedAcrossTheWallAreRejected) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  auto shifted = [&](double dx, const std::string& tag) {
    MeshFiles m = f;
    m.planes = edited_copy(f.planes, tag, [&](nlohmann::json& j) {
      for (auto& p : j["planes"]) p["origin"][0] = p["origin"][0].get<double>() + dx;
      for (auto& c : j["centerline"]["samples"]) c["point"][0] = c["point"][0].get<double>() + dx;
    });
    return m;
  };
  const std::string ok = fresh_out("shift_small");
  const CliResult small = fiber_assign(standard_args(shifted(0.0005, "planes_shift_small"), ok), "shift_small");
  EXPECT_EQ(small.status, 0) << small.err;
  const std::string out = fresh_out("shift_large");
  const CliResult large = fiber_assign(standard_args(shifted(0.005, "planes_shift_large"), out), "shift_large");
  expect_one_line_error(large, "field 'planes[0].origin' = [0.005,");
  expect_one_line_error(large, "mm from the centre");
  expect_one_line_error(large, "mm (10% of semi_minor + half the ");
  EXPECT_TRUE(nothing_written(out));
}

}  // namespace
}  // namespace gisim::fiber::test
