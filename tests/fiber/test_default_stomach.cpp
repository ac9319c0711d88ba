// Acceptance checks on the default stomach: the real chain stomach-geom ->
// fiber-assign on a coarse mesh of data/stomach.json, then the figures of the quality report.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <map>

#include "analytic_meshes.hpp"
#include "libgeom/io/vtu_io.hpp"

namespace gisim::fiber::test {
namespace {

namespace fs = std::filesystem;

// Meshes `model` of data/stomach.json at 6 mm into work_dir()/<model>_geometry unless a mesh
// newer than stomach-geom and its parameters is there; runs fiber-assign into a folder of this
// process (ctest runs the tests of this file in parallel processes). Returns that folder.
std::string run_chain(const std::string& model) {
  const std::string geo = work_dir() + "/" + model + "_geometry";
  const std::string out = work_dir() + "/" + model + "_fibers_" + std::to_string(::getpid());
  const std::string tools = GISIM_TOOLS_DIR;
  const std::string params = std::string(GISIM_DATA_DIR) + "/stomach.json";
  const std::string mesh = geo + "/" + model + ".msh";
  const bool fresh = fs::exists(mesh) && fs::last_write_time(mesh) > fs::last_write_time(tools + "/stomach-geom") &&
                     fs::last_write_time(mesh) > fs::last_write_time(params);
  if (!fresh) {
    const std::string cmd = tools + "/stomach-geom --quiet --params " + params + " --model " + model +
                            " --mesh-size 0.006 --out " + geo + " > /dev/null";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("stomach-geom failed: " + cmd);
  }
  fs::remove_all(out);
  const std::string cmd = tools + "/fiber-assign --quiet --mesh " + mesh + " --planes " + geo +
                          "/planes.json --params " + default_params() + " --guide-curves " +
                          std::string(GISIM_DATA_DIR) + "/lm_guide_curves.json --out " + out + " --name fibers";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("fiber-assign failed: " + cmd);
  return out;
}

// The fiber report of the stomach model, computed once per test process.
const nlohmann::json& default_stomach_report() {
  static const nlohmann::json report = [] {
    const std::string out = run_chain("stomach");
    std::ifstream in(out + "/fibers_report.json");
    const nlohmann::json report = nlohmann::json::parse(in);
    fs::remove_all(out);
    return report;
  }();
  return report;
}

const nlohmann::json& layer(const std::string& name) {
  for (const auto& l : default_stomach_report().at("layers"))
    if (l.at("name") == name) return l;
  throw std::runtime_error("no layer " + name + " in the report");
}

TEST(DefaultStomach, CircularFibersArePerpendicularToTheCenterlineP95Under10Degrees) {
  const double p95 = layer("CM").at("deviation_from_perpendicular_to_axis").at("p95_deg").get<double>();
  RecordProperty("cm_deviation_p95_deg", std::to_string(p95));
  EXPECT_LT(p95, 10.0);
}

TEST(DefaultStomach, LongitudinalNeighbourAngleP95Under10Degrees) {
  const double p95 = layer("LM").at("neighbour_angle").at("p95_deg").get<double>();
  RecordProperty("lm_neighbour_p95_deg", std::to_string(p95));
  EXPECT_LT(p95, 10.0);
}

// Fibers lie in the wall's tangent plane: measured against the flat normal of the nearest face,
// so faceting alone gives a few degrees (6 mm mesh: CM P95 3.4, max 11.6 deg). A smooth wall
// normal averaged across the non-manifold ring where cavity and CM/LM interface meet turned
// pyloric CM fibers about 50 deg out of the wall; the max bound catches that.
TEST(DefaultStomach, FibersLieInTheWallTangentPlane) {
  for (const std::string name : {"CM", "LM"}) {
    const auto& d = layer(name).at("deviation_from_perpendicular_to_wall_normal");
    RecordProperty(name + "_wall_p95_deg", std::to_string(d.at("p95_deg").get<double>()));
    EXPECT_LT(d.at("p95_deg").get<double>(), 5.0) << name;
  }
  EXPECT_LT(layer("CM").at("deviation_from_perpendicular_to_wall_normal").at("max_deg").get<double>(), 30.0);
}

// The wall tapers and bends (fundus, antrum), so LM fibers meet the centerline tangent itself at
// up to tens of degrees; within the wall's tangent plane they must follow its direction.
TEST(DefaultStomach, LongitudinalFibersFollowTheCenterlineDirectionInTheWallP95Under10Degrees) {
  const double p95 = layer("LM").at("angle_to_axis_in_wall_plane").at("p95_deg").get<double>();
  RecordProperty("lm_axis_in_wall_p95_deg", std::to_string(p95));
  EXPECT_LT(p95, 10.0);
}

// data/fibers.json's factors give the default stomach (outer half-width 47.5 + 5.5 mm at plane 3) the fixed limits of
// before: 10 mm for control points, 40 mm for elements.
TEST(DefaultStomach, GuideCurveLimitsAreTheFormerFixedOnes) {
  const auto& g = default_stomach_report().at("guide_curves");
  EXPECT_EQ(g.at("model_length_plane").get<int>(), 3);
  EXPECT_NEAR(g.at("max_control_point_offset_allowed").get<double>(), 0.01, 0.005 * 0.01);
  EXPECT_NEAR(g.at("max_element_distance_allowed").get<double>(), 0.04, 0.005 * 0.04);
  EXPECT_LT(g.at("max_element_distance").get<double>(), g.at("max_element_distance_allowed").get<double>());
}

TEST(DefaultStomach, EveryMuscleElementHasAUnitFiber) {
  for (const std::string name : {"CM", "LM"}) {
    const auto& l = layer(name);
    EXPECT_GT(l.at("elements").get<long>(), 1000) << name;
    EXPECT_EQ(l.at("with_fiber").get<long>(), l.at("elements").get<long>()) << name;
    EXPECT_LT(l.at("unit_error_max").get<double>(), 1e-9) << name;
  }
}

TEST(DefaultStomach, EveryPlaneOwnsElementsAndNoElementIsInTwoBands) {
  const auto& activation = default_stomach_report().at("activation");
  ASSERT_EQ(activation.at("planes").size(), 14u);
  for (const auto& p : activation.at("planes")) EXPECT_GT(p.at("elements").get<long>(), 0) << p.at("name");
  EXPECT_EQ(activation.at("elements_in_two_bands").get<long>(), 0);
}

// The combined model: esophageal circular layers (esophagus_CM, LES) get circles about the
// esophagus axis, esophagus_LM the axis, mucosa/submucosa/adventitia no fiber.
TEST(CombinedModel, EsophagusFibersAreCircularAndAxialAboutTheEsophagusAxisWithinOneDegree) {
  const std::string out = run_chain("combined");
  geom::CellFields fields;
  const geom::TetMesh mesh = geom::read_vtu(out + "/fibers.vtu", fields);
  fs::remove_all(out);
  std::ifstream in(work_dir() + "/combined_geometry/planes.json");
  const nlohmann::json planes = nlohmann::json::parse(in);
  const auto& e = planes.at("esophagus");
  const Eigen::Vector3d origin(e.at("axis_origin")[0].get<double>(), e.at("axis_origin")[1].get<double>(),
                               e.at("axis_origin")[2].get<double>());
  const Eigen::Vector3d axis(e.at("axis_direction")[0].get<double>(), e.at("axis_direction")[1].get<double>(),
                             e.at("axis_direction")[2].get<double>());
  const Eigen::MatrixXd& fiber = *fields.find_real("fiber");
  const Eigen::VectorXi& kind = *fields.find_int("fiber_kind");
  std::map<std::string, double> worst;
  std::map<std::string, long> count;
  for (long c = 0; c < mesh.tets.rows(); ++c) {
    const std::string& layer = mesh.region_names[static_cast<std::size_t>(mesh.tet_region(c))];
    if (layer.rfind("esophagus", 0) != 0 && layer != "LES") continue;
    ++count[layer];
    const Eigen::Vector3d f = fiber.row(c).transpose();
    if (layer == "esophagus_CM" || layer == "LES") {
      ASSERT_EQ(kind(c), 1) << layer;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (int k = 0; k < 4; ++k) centroid += 0.25 * mesh.nodes.row(mesh.tets(c, k)).transpose();
      Eigen::Vector3d radial = centroid - origin;
      radial -= radial.dot(axis) * axis;
      const Eigen::Vector3d circle = axis.cross(radial).normalized();
      worst[layer] = std::max(worst[layer], std::acos(std::min(1.0, std::abs(f.dot(circle)))) * 180.0 / M_PI);
    } else if (layer == "esophagus_LM") {
      ASSERT_EQ(kind(c), 2);
      worst[layer] = std::max(worst[layer], std::acos(std::min(1.0, std::abs(f.dot(axis)))) * 180.0 / M_PI);
    } else {
      ASSERT_EQ(kind(c), 0) << layer;
      ASSERT_EQ(f.norm(), 0.0) << layer;
    }
  }
  for (const std::string layer : {"esophagus_CM", "LES", "esophagus_LM", "esophagus_mucosa"})
    EXPECT_GT(count[layer], 100) << layer;
  for (const std::string layer : {"esophagus_CM", "LES", "esophagus_LM"}) {
    RecordProperty(layer + "_worst_deg", std::to_string(worst[layer]));
    EXPECT_LT(worst[layer], 1.0) << layer << ": largest angle to the analytic fiber [deg]";
  }
}

}  // namespace
}  // namespace gisim::fiber::test
