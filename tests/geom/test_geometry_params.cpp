// Parameter validation: each invalid value gives an error naming the file, field, value and range.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "libgeom/stomach/geometry_params.hpp"

using namespace gisim::geom;

namespace {
const std::string kDefaults = std::string(GISIM_DATA_DIR) + "/stomach.json";

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    read_geometry_params(kDefaults, overrides);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::vector<std::string>& overrides, const std::vector<std::string>& fragments) {
  const std::string m = error_of(overrides);
  ASSERT_FALSE(m.empty()) << "no error for " << overrides.front();
  EXPECT_EQ(m.find('\n'), std::string::npos) << "message must be one line: " << m;
  for (const auto& f : fragments) EXPECT_NE(m.find(f), std::string::npos) << "'" << f << "' missing in: " << m;
}
}  // namespace

TEST(GeometryParams, DefaultsAreValid) {
  const GeometryParams p = read_geometry_params(kDefaults);
  EXPECT_EQ(p.stomach.sections.size(), 14u);
  EXPECT_DOUBLE_EQ(p.stomach.cm_thickness, 0.00275);
  EXPECT_DOUBLE_EQ(p.stomach.lm_thickness, 0.00275);
  EXPECT_EQ(p.esophagus.layers.size(), 5u);
}

TEST(GeometryParams, NegativeThicknessNamesFieldValueAndRange) {
  expect_error({"stomach.cm_thickness=-0.001"},
               {"stomach.json: field 'stomach.cm_thickness' = -0.001: allowed [0.0001, 0.02] m"});
}

TEST(GeometryParams, SectionCountAndPylorusIndexAreChecked) {
  expect_error({"stomach.sections=" + std::string(R"([{"position":0,"semi_major":0.03,"semi_minor":0.03}])")},
               {"field 'stomach.sections' = [{", "must be an array of 14 entries"});
  const std::string m = error_of({"stomach.pylorus_plane=15"});
  EXPECT_NE(m.find("field 'stomach.pylorus_plane' = 15: must be an integer in [1, 14]"), std::string::npos) << m;
}

TEST(GeometryParams, UnknownKeyIsAnError) {
  expect_error({"stomach.cm_thicknes=0.003"},
               {"field 'stomach.cm_thicknes' = 0.003: unknown key; allowed here: centerline_xz, cm_thickness"});
  expect_error({"mesh.sise=0.003"}, {"field 'mesh.sise' = 0.003: unknown key"});
}

TEST(GeometryParams, WrongTypesAndChoicesAreErrors) {
  expect_error({"mesh.size=\"fine\""}, {"field 'mesh.size' = \"fine\": must be a number"});
  expect_error({"mesh.algorithm=netgen"}, {"field 'mesh.algorithm' = \"netgen\": must be one of: delaunay, hxt"});
  expect_error({"esophagus.les_offset=0.09"}, {"field 'esophagus.les_offset'", "runs past the tube length"});
  expect_error({"nosuch.size=1"}, {"field 'nosuch' = (missing): is not an object", "--set 'nosuch.size=1'"});
}

TEST(GeometryParams, SectionErrorsNameTheSection) {
  // Copies of the defaults with one bad section each, read back from a file.
  nlohmann::json defaults;
  std::ifstream(kDefaults) >> defaults;
  const auto dir = std::filesystem::temp_directory_path() / "gisim_params_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "bad.json").string();
  auto error_with = [&](const std::string& field, int section, double value) {
    nlohmann::json j = defaults;
    j["stomach"]["sections"][section][field] = value;
    std::ofstream(path) << j.dump();
    try {
      read_geometry_params(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string wide = error_with("semi_minor", 3, 0.06);
  EXPECT_NE(wide.find("bad.json: field 'stomach.sections[3].semi_minor' = 0.06: "), std::string::npos) << wide;
  EXPECT_NE(wide.find("exceeds semi_major"), std::string::npos) << wide;
  const std::string order = error_with("position", 5, 0.1);
  EXPECT_NE(order.find("field 'stomach.sections[5].position' = 0.1: "), std::string::npos) << order;
  std::filesystem::remove_all(dir);
}
