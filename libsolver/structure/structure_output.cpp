#include "libsolver/structure/structure_output.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <stdexcept>

#include "libgeom/io/vtk_xml_file.hpp"
#include "libsolver/io/vtk_output.hpp"

namespace gisim::solver {

namespace {

vtkSmartPointer<vtkDoubleArray> cell_scalars(const char* name, const Eigen::VectorXd& v) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a->SetValue(i, v(i));
  return a;
}

vtkSmartPointer<vtkDoubleArray> point_vectors(const char* name, const geom::Points3& v) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(v.rows());
  for (Eigen::Index i = 0; i < v.rows(); ++i) a->SetTuple3(i, v(i, 0), v(i, 1), v(i, 2));
  return a;
}

}  // namespace

void write_structure_vtu(const std::string& path, const StructureFrame& f, geom::VtkCompression compression) {
  if (!f.reference || !f.positions || !f.velocities || !f.lambda || !f.J || !f.fiber_stretch || !f.activation_plane)
    throw std::invalid_argument("write_structure_vtu: every array of the frame is required");
  const geom::TetMesh& m = *f.reference;
  const Eigen::Index n = m.nodes.rows(), cells = m.tets.rows();
  if (f.positions->rows() != n || f.velocities->rows() != n || f.lambda->size() != cells || f.J->size() != cells ||
      f.fiber_stretch->size() != cells || f.activation_plane->size() != cells || m.tet_region.size() != cells)
    throw std::invalid_argument("write_structure_vtu: array sizes do not match the mesh");
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  for (Eigen::Index i = 0; i < n; ++i)
    points->SetPoint(i, (*f.positions)(i, 0), (*f.positions)(i, 1), (*f.positions)(i, 2));
  grid->SetPoints(points);
  grid->Allocate(cells);
  for (Eigen::Index e = 0; e < cells; ++e) {
    const vtkIdType ids[4] = {m.tets(e, 0), m.tets(e, 1), m.tets(e, 2), m.tets(e, 3)};
    grid->InsertNextCell(VTK_TETRA, 4, ids);
  }
  grid->GetPointData()->AddArray(point_vectors("displacement", geom::Points3(*f.positions - m.nodes)));
  grid->GetPointData()->AddArray(point_vectors("velocity", *f.velocities));
  auto layer = vtkSmartPointer<vtkIntArray>::New();
  layer->SetName("layer");
  auto plane = vtkSmartPointer<vtkIntArray>::New();
  plane->SetName("activation_plane");
  layer->SetNumberOfValues(cells);
  plane->SetNumberOfValues(cells);
  for (Eigen::Index e = 0; e < cells; ++e) {
    layer->SetValue(e, m.tet_region(e));
    plane->SetValue(e, (*f.activation_plane)(e));
  }
  grid->GetCellData()->AddArray(layer);
  grid->GetCellData()->AddArray(plane);
  grid->GetCellData()->AddArray(cell_scalars("lambda", *f.lambda));
  grid->GetCellData()->AddArray(cell_scalars("J", *f.J));
  grid->GetCellData()->AddArray(cell_scalars("fiber_stretch", *f.fiber_stretch));
  auto time = vtkSmartPointer<vtkDoubleArray>::New();
  time->SetName("TimeValue");
  time->InsertNextValue(f.time);
  grid->GetFieldData()->AddArray(time);

  auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
  writer->SetInputData(grid);
  geom::write_vtk_xml_atomically(writer, path, compression);
}

}  // namespace gisim::solver
