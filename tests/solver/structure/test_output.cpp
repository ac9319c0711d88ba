// Structure output: the .vtu frame reads back (VTK's own reader and gisim's read_vtu) with the
// deformed points, the displacement and velocity point arrays and the per-cell fields.
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <filesystem>

#include "libgeom/io/vtu_io.hpp"
#include "libsolver/structure/elastic_model.hpp"
#include "libsolver/structure/structure_output.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;

TEST(StructureOutput, FrameReadsBack) {
  test::Tube t = test::make_tube(0.01, 0.013, 0.02, 1, 8, 2);
  t.s.activation_plane.setConstant(7);
  ElasticModel model(t.s.mesh.nodes, t.s.mesh.tets, t.s.fiber, element_materials(t.s, MaterialTable{}));
  geom::Points3 x = t.s.mesh.nodes, u(x.rows(), 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    x(i, 0) *= 1.1;
    u.row(i) << 0.01 * i, -0.02, 0.5;
  }
  Eigen::VectorXd lambda = Eigen::VectorXd::Constant(model.element_count(), 0.8), J, stretch;
  model.element_measures(x, J, stretch);
  StructureFrame f;
  f.time = 0.25;
  f.reference = &t.s.mesh;
  f.positions = &x;
  f.velocities = &u;
  f.lambda = &lambda;
  f.J = &J;
  f.fiber_stretch = &stretch;
  f.activation_plane = &t.s.activation_plane;
  const auto dir = std::filesystem::temp_directory_path() / "gisim_structure_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "frame.vtu").string();
  write_structure_vtu(path, f, geom::VtkCompression::LZ4);

  geom::CellFields cells;
  const geom::TetMesh back = geom::read_vtu(path, cells);
  EXPECT_LT((back.nodes - x).cwiseAbs().maxCoeff(), 1e-15);
  ASSERT_NE(cells.find_real("J"), nullptr);
  EXPECT_LT((cells.find_real("J")->col(0) - J).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((cells.find_real("fiber_stretch")->col(0) - stretch).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(J.mean(), 1.1, 1e-12);  // uniform 10% stretch along x
  EXPECT_EQ(cells.find_int("activation_plane")->maxCoeff(), 7);

  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkDataArray* disp = reader->GetOutput()->GetPointData()->GetArray("displacement");
  vtkDataArray* vel = reader->GetOutput()->GetPointData()->GetArray("velocity");
  ASSERT_NE(disp, nullptr);
  ASSERT_NE(vel, nullptr);
  double worst = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(disp->GetComponent(i, c) - (x(i, c) - t.s.mesh.nodes(i, c))));
      worst = std::max(worst, std::abs(vel->GetComponent(i, c) - u(i, c)));
    }
  EXPECT_LT(worst, 1e-15);
}
