// Inputs found by the fuzz targets (tests/fuzz) that crashed or ran away in libgeom's readers,
// kept as seeds in tests/fuzz/corpus/<target>/regression_*; each must now be a clean
// std::runtime_error naming the file. A valid ASCII seed checks the reader still accepts what
// VTK wrote by hand.
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "libgeom/io/vtu_io.hpp"

using namespace gisim::geom;

namespace {

const std::string kFiberMeshSeeds = std::string(GISIM_DATA_DIR) + "/../tests/fuzz/corpus/fiber_mesh/";

// The message of the std::runtime_error read_vtu throws for `file` ("" if it does not throw).
std::string read_vtu_error(const std::string& file) {
  CellFields fields;
  try {
    read_vtu(kFiberMeshSeeds + file, fields);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(VtuFuzzRegressions, ValidAsciiSeedReads) {
  CellFields fields;
  const TetMesh mesh = read_vtu(kFiberMeshSeeds + "two_tets.vtu", fields);
  EXPECT_EQ(mesh.nodes.rows(), 5);
  EXPECT_EQ(mesh.tets.rows(), 2);
  EXPECT_EQ(mesh.region_names, (std::vector<std::string>{"CM", "LM"}));
  ASSERT_NE(fields.find_real("fiber"), nullptr);
  EXPECT_EQ((*fields.find_real("fiber"))(1, 2), 1.0);
  // Both tets are reoriented to the positive volume of a right-angled corner of 1 cm legs.
  EXPECT_NEAR(region_volume(mesh, -1), 2 * 1e-6 / 6, 1e-20);
}

// VTK 9.1 dereferenced the missing PointData element while reporting a cell array it could
// not parse ("+" for a number): a segmentation fault.
TEST(VtuFuzzRegressions, UnparsableCellArrayWithoutPointDataIsAnError) {
  const std::string message = read_vtu_error("regression_unparsable_cell_array.vtu");
  EXPECT_NE(message.find("regression_unparsable_cell_array.vtu"), std::string::npos) << message;
}

// A VTK_TETRA cell with 3 points made the reader read a fourth index past the cell.
TEST(VtuFuzzRegressions, TetrahedronWithThreePointsIsAnError) {
  const std::string message = read_vtu_error("short_tet.vtu");
  EXPECT_NE(message.find("cell 0 is a tetrahedron with 3 points"), std::string::npos) << message;
}

// Without layer_names the reader generated a name for every id up to the largest: 2e9 names.
TEST(VtuFuzzRegressions, HugeLayerIdWithoutNamesIsAnErrorAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = read_vtu_error("regression_unnamed_huge_layer.vtu");
  EXPECT_NE(message.find("layer id 2000000000 without a 'layer_names' array"), std::string::npos) << message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

// Two cell arrays named "arc_length": VTK 9.1 read into the array the second one replaced and
// dereferenced null.
TEST(VtuFuzzRegressions, RepeatedCellArrayNameIsAnError) {
  const std::string message = read_vtu_error("regression_repeated_array_name.vtu");
  EXPECT_NE(message.find("CellData holds two arrays named 'arc_length'"), std::string::npos) << message;
}

// A FieldData array of type "SAtring": VTK 9.1 created no array and dereferenced null.
TEST(VtuFuzzRegressions, UnknownArrayTypeIsAnError) {
  const std::string message = read_vtu_error("regression_unknown_array_type.vtu");
  EXPECT_NE(message.find("Array of type 'SAtring'"), std::string::npos) << message;
}

// layer_names with NumberOfTuples="1" and two strings: VTK 9.1 wrote past the string array.
TEST(VtuFuzzRegressions, StringArrayLongerThanItsTuplesIsAnError) {
  const std::string message = read_vtu_error("regression_string_array_overflow.vtu");
  EXPECT_NE(message.find("string array holds 2 strings; NumberOfTuples says 1"), std::string::npos) << message;
}

// The same with the format attribute misspelt ("fkrmat"): VTK 9.1 reads it as ASCII.
TEST(VtuFuzzRegressions, StringArrayOfNoFormatLongerThanItsTuplesIsAnError) {
  const std::string message = read_vtu_error("regression_string_array_overflow_no_format.vtu");
  EXPECT_NE(message.find("string array holds 2 strings; NumberOfTuples says 1"), std::string::npos) << message;
}
