#include "libsolver/io/vtk_output.hpp"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "libgeom/core/atomic_file.hpp"
#include "libgeom/io/vtk_xml_file.hpp"

namespace gisim::solver {

namespace {

vtkNew<vtkDoubleArray> cell_array(const char* name, int components, long count) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(count);
  return a;
}

}  // namespace

void write_fields_vti(const std::string& path, const FlowSolver& solver, geom::VtkCompression compression) {
  const Grid& g = solver.grid();
  const FlowState& s = solver.state();
  const long n = g.cell_count();
  vtkNew<vtkImageData> image;
  image->SetDimensions(g.n[0] + 1, g.n[1] + 1, g.n[2] + 1);
  image->SetOrigin(g.lower[0], g.lower[1], g.lower[2]);
  image->SetSpacing(g.h, g.h, g.h);
  Field rho = make_field(g), mu = make_field(g);
  solver.density_at_cells(rho);
  solver.viscosity_at_cells(mu);
  auto velocity = cell_array("velocity", 3, n);
  auto pressure = cell_array("pressure", 1, n);
  auto density = cell_array("density", 1, n);
  auto viscosity = cell_array("viscosity", 1, n);
  auto level_set = cell_array("level_set", 1, n);
  auto vorticity = cell_array("vorticity_magnitude", 1, n);
  // Cell-centred velocity with its ghosts so central differences work at the edges.
  std::array<Field, 3> uc;
  for (int c = 0; c < 3; ++c) {
    uc[c] = make_field(g);
    const std::ptrdiff_t sc = g.stride(c);
    for (std::size_t i = 0; i + sc < g.size(); ++i) uc[c][i] = 0.5 * (s.velocity.c[c][i] + s.velocity.c[c][i + sc]);
  }
  const double inv_2h = 0.5 / g.h;
  long cell = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i, ++cell) {
        const std::ptrdiff_t c = g.index(i, j, k);
        auto d = [&](int comp, int dir) {
          return (uc[comp][c + g.stride(dir)] - uc[comp][c - g.stride(dir)]) * inv_2h;
        };
        const double wx = d(2, 1) - d(1, 2), wy = d(0, 2) - d(2, 0), wz = d(1, 0) - d(0, 1);
        velocity->SetTuple3(cell, uc[0][c], uc[1][c], uc[2][c]);
        pressure->SetValue(cell, s.pressure[c]);
        density->SetValue(cell, rho[c]);
        viscosity->SetValue(cell, mu[c]);
        level_set->SetValue(cell, s.level_set[c]);
        vorticity->SetValue(cell, std::sqrt(wx * wx + wy * wy + wz * wz));
      }
  for (vtkDoubleArray* a :
       {velocity.Get(), pressure.Get(), density.Get(), viscosity.Get(), level_set.Get(), vorticity.Get()})
    image->GetCellData()->AddArray(a);
  auto time = cell_array("TimeValue", 1, 1);
  time->SetValue(0, s.time);
  image->GetFieldData()->AddArray(time);
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  geom::write_vtk_xml_atomically(writer, path, compression);
}

long write_zero_level_set_vtp(const std::string& path, const Grid& g, const Field& phi,
                              geom::VtkCompression compression) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(g.n[0], g.n[1], g.n[2]);
  image->SetOrigin(g.lower[0] + 0.5 * g.h, g.lower[1] + 0.5 * g.h, g.lower[2] + 0.5 * g.h);
  image->SetSpacing(g.h, g.h, g.h);
  auto values = cell_array("level_set", 1, g.cell_count());
  long p = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) values->SetValue(p++, phi[g.index(i, j, k)]);
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 0.0);
  contour->ComputeNormalsOn();
  contour->Update();
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputConnection(contour->GetOutputPort());
  geom::write_vtk_xml_atomically(writer, path, compression);
  return contour->GetOutput()->GetNumberOfCells();
}

void write_slice_png(const std::string& path, const FlowSolver& solver, int axis, double position, SliceField field) {
  const Grid& g = solver.grid();
  const FlowState& s = solver.state();
  const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;  // image x and y (up): x-z, y-z or x-y
  const int layer = std::clamp(int(std::floor((position - g.lower[axis]) / g.h)), 0, g.n[axis] - 1);
  Field rho;
  if (field == SliceField::Density) {
    rho = make_field(g);
    solver.density_at_cells(rho);
  }
  std::vector<double> values(std::size_t(g.n[a]) * g.n[b]);
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (int jb = 0; jb < g.n[b]; ++jb)
    for (int ja = 0; ja < g.n[a]; ++ja) {
      int idx[3];
      idx[axis] = layer;
      idx[a] = ja;
      idx[b] = jb;
      const std::ptrdiff_t c = g.index(idx[0], idx[1], idx[2]);
      double v = 0;
      switch (field) {
        case SliceField::Density:
          v = rho[c];
          break;
        case SliceField::Pressure:
          v = s.pressure[c];
          break;
        case SliceField::LevelSet:
          v = s.level_set[c];
          break;
        case SliceField::Speed:
          for (int d = 0; d < 3; ++d) {
            const double u = 0.5 * (s.velocity.c[d][c] + s.velocity.c[d][c + g.stride(d)]);
            v += u * u;
          }
          v = std::sqrt(v);
          break;
      }
      values[std::size_t(ja) + std::size_t(g.n[a]) * jb] = v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  // Whole pixels per cell, at least ~512 pixels across, so small grids stay visible.
  const int zoom = std::max(1, 512 / std::max(g.n[a], g.n[b]));
  const int width = g.n[a] * zoom, height = g.n[b] * zoom;
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(vtkIdType(width) * height);
  const double range = hi > lo ? hi - lo : 1.0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double t =
          (values[std::size_t(x / zoom) + std::size_t(g.n[a]) * (y / zoom)] - lo) / range;  // 0 blue, 0.5 white, 1 red
      const double r = t < 0.5 ? 2 * t : 1.0, gr = t < 0.5 ? 2 * t : 2 * (1 - t), bl = t < 0.5 ? 1.0 : 2 * (1 - t);
      rgb->SetTuple3(vtkIdType(x) + vtkIdType(width) * y, 255 * r, 255 * gr, 255 * bl);
    }
  image->GetPointData()->SetScalars(rgb);
  core::write_file_atomically(path, [&](const std::string& tmp) {
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(image);
    writer->Write();
    if (writer->GetErrorCode() != 0) throw std::runtime_error(path + ": PNG write failed");
  });
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) { write_pvd_parts(path, {&entries}); }

void write_pvd_parts(const std::string& path, const std::vector<const std::vector<PvdEntry>*>& series) {
  core::write_atomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    char buf[64];
    for (std::size_t part = 0; part < series.size(); ++part)
      for (const PvdEntry& e : *series[part]) {
        std::snprintf(buf, sizeof buf, "%.17g", e.time);
        out << "    <DataSet timestep=\"" << buf << "\" part=\"" << part << "\" file=\"" << e.file << "\"/>\n";
      }
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace gisim::solver
