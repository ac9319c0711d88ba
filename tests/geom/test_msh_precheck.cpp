// precheck_msh refuses what Gmsh 4.8's parser would crash on, with the file and line; read_msh
// still reads valid ASCII 4.1 and 2.2 meshes. The crash inputs are fuzz_msh's regression seeds.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "libgeom/mesh/msh_io.hpp"
#include "libgeom/mesh/msh_precheck.hpp"

using namespace gisim::geom;
namespace fs = std::filesystem;

namespace {

const std::string kMshSeeds = std::string(GISIM_DATA_DIR) + "/../tests/fuzz/corpus/msh/";

std::string precheck_error(const std::string& path) {
  try {
    precheck_msh(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The two-tet 4.1 seed with `from` replaced by `to`, written to a scratch file.
std::string edited_seed(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(kMshSeeds + "two_tets_v41.msh");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = (fs::temp_directory_path() / ("gisim_precheck_" + name + ".msh")).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(MshPrecheck, ValidSeedsRead) {
  const TetMesh v41 = read_msh(kMshSeeds + "two_tets_v41.msh");
  EXPECT_EQ(v41.nodes.rows(), 5);
  EXPECT_EQ(v41.tets.rows(), 2);
  EXPECT_EQ(v41.region_names, (std::vector<std::string>{"CM", "LM"}));
  EXPECT_EQ(v41.tris.rows(), 1);
  EXPECT_NEAR(region_volume(v41, -1), 2.0 / 6, 1e-15);
  const TetMesh v22 = read_msh(kMshSeeds + "one_tet_v22.msh");
  EXPECT_EQ(v22.tets.rows(), 1);
  EXPECT_NEAR(region_volume(v22, -1), 1.0 / 6, 1e-15);
}

// GModel::_readMSH4 allocated the declared 999999999999 nodes.
TEST(MshPrecheck, HugeNodeCountIsRefused) {
  const std::string f = kMshSeeds + "regression_huge_node_count.msh";
  EXPECT_EQ(precheck_error(f),
            f + ": line 5: the node count 999999999999 is more than the rest of the file can hold (at most 29)");
}

// GModel::setPhysicalName dereferenced a null pointer for dimension 6.
TEST(MshPrecheck, PhysicalNameOfDimension6IsRefused) {
  const std::string f = kMshSeeds + "regression_physical_name_dimension_6.msh";
  EXPECT_EQ(precheck_error(f), f + ": line 8: the physical dimension 6 is out of range (0..3 allowed)");
  EXPECT_THROW(read_msh(f), std::runtime_error);
}

// GModel::_readMSH2 dereferenced the missing node 4 (its $Nodes holds tags 1, 2, 3 and 0).
TEST(MshPrecheck, V22NodeTagZeroIsRefused) {
  const std::string f = kMshSeeds + "regression_v22_unknown_node_tag.msh";
  EXPECT_EQ(precheck_error(f), f + ": line 9: the node tag 0 is out of range (1..129 allowed)");
}

// Gmsh reads a marker's line whole and the counts after it with fscanf: "$Nodes 3" made it read
// the next line's "5 1 5" and the following "2" as the header, then free an array it never
// allocated (found by fuzz_msh with the check above in place).
TEST(MshPrecheck, SectionMarkerSharingItsLineIsRefused) {
  const std::string f = kMshSeeds + "regression_marker_line_with_count.msh";
  EXPECT_EQ(precheck_error(f), f + ": line 16: '3' after $Nodes (nothing else on its line)");
}

TEST(MshPrecheck, ElementNamingAMissingNodeIsRefused) {
  const std::string f = edited_seed("missing_node", "2 1 2 3 4\n", "2 1 2 3 7\n");
  EXPECT_EQ(precheck_error(f), f + ": line 37: element 2 names node 7, which is not in $Nodes (nodes of $Nodes only)");
  fs::remove(f);
}

TEST(MshPrecheck, UnclosedSectionIsRefused) {
  const std::string f = edited_seed("unclosed", "$EndElements\n", "");
  EXPECT_EQ(precheck_error(f), f + ": line 40: file ends where $EndElements was expected");
  fs::remove(f);
}

TEST(MshPrecheck, CountLargerThanTheFileIsRefused) {
  const std::string f = edited_seed("big_count", "3 2 4 1\n", "3 2 4 100000\n");
  const std::string message = precheck_error(f);
  EXPECT_EQ(
      message.rfind(
          f + ": line 38: the element block's element count 100000 is more than the rest of the file can hold", 0),
      0u)
      << message;
  fs::remove(f);
}

TEST(MshPrecheck, BinaryAndOtherVersionsAreRefused) {
  const std::string binary = edited_seed("binary", "4.1 0 8", "4.1 1 8");
  EXPECT_EQ(precheck_error(binary), binary + ": line 2: a binary .msh file (ASCII MSH 4.1 or 2.2 allowed)");
  const std::string v40 = edited_seed("v40", "4.1 0 8", "4 0 8");
  EXPECT_EQ(precheck_error(v40), v40 + ": line 2: MSH version 4 (ASCII MSH 4.1 or 2.2 allowed)");
  const std::string nan = edited_seed("nan", "0 0 -1\n", "0 0 nan\n");
  EXPECT_EQ(precheck_error(nan), nan + ": line 30: a node coordinate nan is not finite");
  for (const auto& f : {binary, v40, nan}) fs::remove(f);
}

// A 4.1 file the size of the default stomach mesh (~10 MB): the check is one pass.
TEST(MshPrecheck, TenMegabyteMeshIsCheckedQuickly) {
  const std::string path = (fs::temp_directory_path() / "gisim_precheck_large.msh").string();
  const long nodes = 200000, tets = 150000;
  {
    std::ofstream out(path);
    out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 " << nodes << " 1 " << nodes << "\n3 1 0 " << nodes << "\n";
    for (long i = 1; i <= nodes; ++i) out << i << "\n";
    out.precision(16);
    for (long i = 1; i <= nodes; ++i) out << 0.001 * i << " " << 0.002 * i + 0.3 << " " << -0.0001 * i << "\n";
    out << "$EndNodes\n$Elements\n1 " << tets << " 1 " << tets << "\n3 1 4 " << tets << "\n";
    for (long e = 1; e <= tets; ++e) out << e << " " << e << " " << e + 1 << " " << e + 2 << " " << e + 3 << "\n";
    out << "$EndElements\n";
  }
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(precheck_error(path), "");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("precheck of %.1f MB: %.3f s\n", static_cast<double>(fs::file_size(path)) / 1e6, seconds);
  EXPECT_LT(seconds, 2.0);
  fs::remove(path);
}
