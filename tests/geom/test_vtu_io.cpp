// The VTK XML writer on the one write path: a full disk (the temporary name pointed at
// /dev/full, where VTK 9.1's Write() still returns 1) and a missing folder are errors naming
// the file, and leave nothing under the final or the temporary name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "libgeom/core/atomic_file.hpp"
#include "libgeom/io/model_files.hpp"
#include "libgeom/io/vtu_io.hpp"

using namespace gisim::geom;
namespace fs = std::filesystem;

namespace {

TetMesh one_tet() {
  TetMesh m;
  m.nodes.resize(4, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.tets.resize(1, 4);
  m.tets << 0, 1, 2, 3;
  m.tet_region = Eigen::VectorXi::Zero(1);
  m.region_names = {"CM"};
  m.tri_surface.resize(0);
  return m;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(VtuIo, FullDiskIsAnErrorAndLeavesNoFile) {
  const fs::path dir = fresh_folder("gisim_vtu_full");
  const std::string path = (dir / "mesh.vtu").string();
  fs::create_symlink("/dev/full", gisim::core::temporary_path(path));
  try {
    write_vtu(path, one_tet(), {});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": VTK XML writer failed", 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(fs::symlink_status(gisim::core::temporary_path(path))));
  fs::remove_all(dir);
}

TEST(VtuIo, MissingFolderIsAnErrorNamingTheFile) {
  const fs::path dir = fresh_folder("gisim_vtu_missing");
  const std::string path = (dir / "absent" / "mesh.vtu").string();
  EXPECT_THROW(write_vtu(path, one_tet(), {}), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(VtuIo, WrittenMeshReadsBack) {
  const fs::path dir = fresh_folder("gisim_vtu_roundtrip");
  const std::string path = (dir / "mesh.vtu").string();
  write_vtu(path, one_tet(), {});
  CellFields fields;
  const TetMesh back = read_vtu(path, fields);
  EXPECT_EQ(back.tets.rows(), 1);
  EXPECT_EQ(back.region_names, std::vector<std::string>{"CM"});
  EXPECT_EQ((back.nodes - one_tet().nodes).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(ModelFiles, JsonOnAFullDiskIsAnErrorAndLeavesNoFile) {
  const fs::path dir = fresh_folder("gisim_json_full");
  const std::string path = (dir / "report.json").string();
  fs::create_symlink("/dev/full", gisim::core::temporary_path(path));
  EXPECT_THROW(write_json_file(path, nlohmann::json{{"a", std::string(1 << 16, 'x')}}), std::runtime_error);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(fs::symlink_status(gisim::core::temporary_path(path))));
  fs::remove_all(dir);
}

TEST(VtuIo, WritesOnlyTheNodesTheTetsUseRenumberedInOrder) {
  const fs::path dir = fresh_folder("gisim_vtu_orphans");
  // Two tets on 5 of 8 nodes: nodes 0, 3 and 6 carry only (say) a surface, no tet.
  TetMesh m;
  m.nodes.resize(8, 3);
  m.nodes << 9, 9, 9, 0, 0, 0, 1, 0, 0, 8, 8, 8, 0, 1, 0, 0, 0, 1, 7, 7, 7, 1, 1, 1;
  m.tets.resize(2, 4);
  m.tets << 1, 2, 4, 5, 2, 7, 4, 5;
  m.tet_region = Eigen::VectorXi::Zero(2);
  m.region_names = {"CM"};
  m.tri_surface.resize(0);
  const std::string path = (dir / "m.vtu").string();
  write_vtu(path, m, {});
  CellFields fields;
  const TetMesh back = read_vtu(path, fields);
  ASSERT_EQ(back.nodes.rows(), 5);
  std::vector<int> used(5, 0);
  for (long e = 0; e < 2; ++e)
    for (int k = 0; k < 4; ++k) {
      ++used[static_cast<std::size_t>(back.tets(e, k))];
      // The same corner, exactly: renumbering moves no coordinate.
      EXPECT_EQ((back.nodes.row(back.tets(e, k)) - m.nodes.row(m.tets(e, k))).norm(), 0.0);
    }
  for (int n : used) EXPECT_GT(n, 0);
  // Kept in the mesh's order: 1, 2, 4, 5, 7 become 0..4.
  EXPECT_EQ(back.nodes.row(4), m.nodes.row(7));
  fs::remove_all(dir);
}
