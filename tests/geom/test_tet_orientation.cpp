// Untrusted tet meshes: orient_tets, and both readers through it, accept a reversed orientation
// or a swapped vertex order but refuse a tangled mesh (tets that overlap).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "libgeom/io/vtu_io.hpp"
#include "libgeom/mesh/msh_io.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

using namespace gisim::geom;
namespace fs = std::filesystem;

namespace {

// The unit cube as 12 positive tets: each face's two triangles (listed counter-clockwise seen
// from outside) coned to the centre node 8. Tets 0-1 stand on the face z = 0.
TetMesh cube() {
  TetMesh m;
  m.nodes.resize(9, 3);
  m.nodes << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 0.5, 0.5, 0.5;
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  m.tets.resize(12, 4);
  for (int f = 0; f < 6; ++f) {
    m.tets.row(2 * f) << faces[f][0], faces[f][2], faces[f][1], 8;
    m.tets.row(2 * f + 1) << faces[f][0], faces[f][3], faces[f][2], 8;
  }
  m.tet_region = Eigen::VectorXi::Zero(12);
  m.region_names = {"CM"};
  m.tri_surface.resize(0);
  return m;
}

double total_volume(const TetMesh& m) { return region_volume(m, -1); }

double min_tet_volume(const TetMesh& m) {
  double v = 1e300;
  for (long e = 0; e < m.tets.rows(); ++e)
    v = std::min(v, tet_signed_volume(m.nodes.row(m.tets(e, 0)), m.nodes.row(m.tets(e, 1)), m.nodes.row(m.tets(e, 2)),
                                      m.nodes.row(m.tets(e, 3))));
  return v;
}

// The centre pushed through the bottom face: tets 0-1 invert and overlap the four side tets on
// the bottom edges.
TetMesh tangled_cube() {
  TetMesh m = cube();
  m.nodes.row(8) << 0.5, 0.5, -0.5;
  return m;
}

std::string thrown_by(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// A Gmsh 2.2 ASCII file of the mesh (one physical volume "CM"), written by hand so that the
// tets keep the order and orientation given.
void write_msh22(const std::string& path, const TetMesh& m) {
  std::ofstream out(path);
  out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 \"CM\"\n$EndPhysicalNames\n$Nodes\n"
      << m.nodes.rows() << "\n";
  out.precision(17);
  for (long i = 0; i < m.nodes.rows(); ++i)
    out << i + 1 << " " << m.nodes(i, 0) << " " << m.nodes(i, 1) << " " << m.nodes(i, 2) << "\n";
  out << "$EndNodes\n$Elements\n" << m.tets.rows() << "\n";
  for (long e = 0; e < m.tets.rows(); ++e)
    out << e + 1 << " 4 2 1 1 " << m.tets(e, 0) + 1 << " " << m.tets(e, 1) + 1 << " " << m.tets(e, 2) + 1 << " "
        << m.tets(e, 3) + 1 << "\n";
  out << "$EndElements\n";
}

struct Folder {
  fs::path dir = fs::temp_directory_path() / ("gisim_tet_orientation_" + std::to_string(::getpid()));
  Folder() { fs::create_directories(dir); }
  ~Folder() { fs::remove_all(dir); }
};

}  // namespace

TEST(OrientTets, ConsistentCubeIsUnchanged) {
  TetMesh m = cube();
  ASSERT_GT(min_tet_volume(m), 0);
  const Tets before = m.tets;
  orient_tets(m, "cube");
  EXPECT_TRUE(m.tets == before);
  EXPECT_NEAR(total_volume(m), 1.0, 1e-15);
}

TEST(OrientTets, ReversedOrientationAndSwappedVerticesAreAccepted) {
  TetMesh reversed = cube();
  for (long e = 0; e < 12; ++e) std::swap(reversed.tets(e, 0), reversed.tets(e, 1));
  EXPECT_NEAR(total_volume(reversed), -1.0, 1e-15);
  orient_tets(reversed, "reversed");
  EXPECT_NEAR(total_volume(reversed), 1.0, 1e-15);
  EXPECT_NEAR(min_tet_volume(reversed), 1.0 / 12, 1e-15);  // every tet: (face area 1/2) * (height 1/2) / 3

  TetMesh swapped = cube();
  for (long e : {1, 4, 9}) std::swap(swapped.tets(e, 1), swapped.tets(e, 3));
  orient_tets(swapped, "swapped");
  EXPECT_NEAR(total_volume(swapped), 1.0, 1e-15);
  EXPECT_NEAR(min_tet_volume(swapped), 1.0 / 12, 1e-15);
}

TEST(OrientTets, TangledMeshIsRefusedCountingTheOverlappingTets) {
  TetMesh m = tangled_cube();
  // The signed volumes still sum to the cube's 1; flipped one by one they would sum to 4/3.
  EXPECT_NEAR(total_volume(m), 1.0, 1e-15);
  EXPECT_NEAR(min_tet_volume(m), -1.0 / 12, 1e-15);
  const std::string what = thrown_by([&] { orient_tets(m, "cube.vtu"); });
  EXPECT_EQ(what.rfind("cube.vtu: 6 tangled elements (first: element 0, which overlaps element ", 0), 0u) << what;
}

TEST(OrientTets, FaceOfThreeTetsIsRefused) {
  TetMesh m = cube();
  m.tets.conservativeResize(13, 4);
  m.tets.row(12) << 0, 1, 2, 8;  // tet 0 again, as a third tet on its faces
  m.tet_region = Eigen::VectorXi::Zero(13);
  const std::string what = thrown_by([&] { orient_tets(m, "three"); });
  EXPECT_NE(what.find("tangled elements (first: element 0,"), std::string::npos) << what;
}

TEST(OrientTets, BothReadersRefuseATangledMeshAndAcceptASwappedOne) {
  const Folder f;
  const std::string vtu = (f.dir / "tangled.vtu").string(), msh = (f.dir / "tangled.msh").string();
  write_vtu(vtu, tangled_cube(), {});
  write_msh22(msh, tangled_cube());
  CellFields fields;
  EXPECT_NE(thrown_by([&] { read_vtu(vtu, fields); }).find(vtu + ": 6 tangled elements (first: element 0,"),
            std::string::npos);
  EXPECT_NE(thrown_by([&] { read_msh(msh); }).find(msh + ": 6 tangled elements (first: element 0,"), std::string::npos);

  TetMesh swapped = cube();
  for (long e : {0, 5, 11}) std::swap(swapped.tets(e, 2), swapped.tets(e, 3));
  const std::string vtu2 = (f.dir / "swapped.vtu").string(), msh2 = (f.dir / "swapped.msh").string();
  write_vtu(vtu2, swapped, {});
  write_msh22(msh2, swapped);
  const TetMesh a = read_vtu(vtu2, fields), b = read_msh(msh2);
  EXPECT_NEAR(total_volume(a), 1.0, 1e-15);
  EXPECT_NEAR(total_volume(b), 1.0, 1e-15);
  EXPECT_NEAR(min_tet_volume(a), 1.0 / 12, 1e-15);
  EXPECT_NEAR(min_tet_volume(b), 1.0 / 12, 1e-15);
}
