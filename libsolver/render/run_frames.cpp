#include "libsolver/render/run_frames.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "libgeom/core/json_reader.hpp"
#include "libsolver/io/vtk_xml_check.hpp"

namespace gisim::solver::render {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw core::InputError(path + ": " + what);
}

template <class Reader>
void read_into(Reader& reader, const std::string& path, const std::string& content) {
  vtkNew<VtkErrorText> errors;
  reader.AddObserver(vtkCommand::ErrorEvent, errors);
  reader.AddObserver(vtkCommand::WarningEvent, errors);
  reader.ReadFromInputStringOn();
  reader.SetInputString(content);
  reader.Update();
  if (!errors->text.empty()) refuse(path, errors->text);
}

}  // namespace

std::string RunFrames::body_pvd(std::size_t i) const {
  return (fs::path(run_dir) / (body_names.at(i) + ".pvd")).string();
}

RunFrames find_run_frames(const std::string& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) refuse(run_dir, "not a folder (a run folder holds the .pvd series of gisim run)");
  RunFrames frames;
  frames.run_dir = run_dir;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(run_dir, ec))
    if (entry.path().extension() == ".pvd" && entry.is_regular_file(ec)) names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const std::string pvd = (fs::path(run_dir) / (name + ".pvd")).string();
    if (name == "run") continue;  // the multiblock index over the others
    if (name == "fields")
      frames.fields = read_series_index(pvd, "fields frame");
    else if (name == "surface")
      frames.surfaces = read_series_index(pvd, "interface frame");
    else {
      frames.body_names.push_back(name);
      frames.bodies.push_back(read_series_index(pvd, "body frame"));
    }
  }
  if (frames.bodies.empty() && frames.fields.empty() && frames.surfaces.empty())
    refuse(run_dir, "no .pvd series (gisim run writes fields.pvd, surface.pvd and one per body)");
  return frames;
}

std::vector<double> frame_times(const RunFrames& frames, const std::vector<double>& requested) {
  const auto& series = !frames.bodies.empty()   ? frames.bodies.front()
                       : !frames.fields.empty() ? frames.fields
                                                : frames.surfaces;
  std::vector<double> times;
  if (requested.empty()) {
    for (const auto& f : series) times.push_back(f.time);
  } else {
    for (double t : requested) {
      const StructureFrameFile* best = &series.front();
      for (const auto& f : series)
        if (std::abs(f.time - t) < std::abs(best->time - t)) best = &f;
      times.push_back(best->time);
    }
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

std::string nearest_file(const std::vector<StructureFrameFile>& series, double time) {
  const StructureFrameFile* best = nullptr;
  for (const auto& f : series)
    if (best == nullptr || std::abs(f.time - time) < std::abs(best->time - time)) best = &f;
  return best ? best->path : std::string();
}

SurfaceMesh read_surface_vtp(const std::string& path) {
  const std::string content = read_checked_vtk_xml(path, "PolyData", {"NumberOfPoints", "NumberOfPolys"}, 0);
  vtkNew<vtkXMLPolyDataReader> reader;
  read_into(*reader, path, content);
  vtkPolyData* poly = reader->GetOutput();
  SurfaceMesh mesh;
  if (poly == nullptr || poly->GetNumberOfPoints() == 0) return mesh;
  const vtkIdType n = poly->GetNumberOfPoints();
  mesh.points.resize(n, 3);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k])) refuse(path, "point " + std::to_string(i) + " has a non-finite coordinate");
      mesh.points(i, k) = p[k];
    }
  }
  if (poly->GetNumberOfVerts() + poly->GetNumberOfLines() + poly->GetNumberOfStrips() > 0)
    refuse(path, "holds vertices, lines or strips; an interface is triangles only");
  vtkCellArray* polys = poly->GetPolys();
  vtkNew<vtkIdList> ids;
  mesh.triangles.reserve(std::size_t(polys->GetNumberOfCells()));
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    if (ids->GetNumberOfIds() != 3)
      refuse(path, "a polygon of " + std::to_string(ids->GetNumberOfIds()) + " points; an interface is triangles");
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const vtkIdType id = ids->GetId(k);
      if (id < 0 || id >= n)
        refuse(path, "triangle " + std::to_string(mesh.triangles.size()) + " has point id " + std::to_string(id) +
                         ", allowed 0.." + std::to_string(n - 1));
      t[std::size_t(k)] = int(id);
    }
    mesh.triangles.push_back(t);
  }
  return mesh;
}

FluidFrame read_fluid_frame(const std::string& path, const std::string& field) {
  const std::string content = read_checked_vtk_xml(path, "ImageData", {}, 0);
  vtkNew<vtkXMLImageDataReader> reader;
  read_into(*reader, path, content);
  vtkImageData* image = reader->GetOutput();
  FluidFrame frame;
  int dims[3];
  image->GetDimensions(dims);
  long long cells = 1;
  for (int k = 0; k < 3; ++k) {
    if (dims[k] < 2) refuse(path, "image dimensions must be >= 2 points on every axis (cell data)");
    frame.n[std::size_t(k)] = dims[k] - 1;
    cells *= dims[k] - 1;
  }
  if (cells > 1'000'000'000LL) refuse(path, std::to_string(cells) + " cells; allowed at most 10^9");
  double origin[3], spacing[3];
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(origin[k]) || !(spacing[k] > 0) || !std::isfinite(spacing[k]) ||
        std::abs(spacing[k] - spacing[0]) > 1e-9 * spacing[0])
      refuse(path, "origin and spacing must be finite, the spacing one positive cube size");
  frame.lower = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  frame.h = spacing[0];
  if (vtkDataArray* tv = image->GetFieldData() ? image->GetFieldData()->GetArray("TimeValue") : nullptr;
      tv && tv->GetNumberOfTuples() == 1)
    frame.time = tv->GetComponent(0, 0);
  auto cell_array = [&](const char* name, int components) {
    vtkDataArray* a = image->GetCellData()->GetArray(name);
    if (a == nullptr) refuse(path, std::string("no cell array '") + name + "'");
    if (a->GetNumberOfComponents() != components || a->GetNumberOfTuples() != cells)
      refuse(path, std::string("cell array '") + name + "' has " + std::to_string(a->GetNumberOfTuples()) + " x " +
                       std::to_string(a->GetNumberOfComponents()) + " values; allowed " + std::to_string(cells) +
                       " x " + std::to_string(components));
    return a;
  };
  vtkDataArray* velocity = cell_array("velocity", 3);
  frame.speed.resize(std::size_t(cells));
  for (vtkIdType c = 0; c < cells; ++c) {
    double v[3];
    velocity->GetTuple(c, v);
    frame.speed[std::size_t(c)] = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!std::isfinite(frame.speed[std::size_t(c)]))
      refuse(path, "cell array 'velocity' [" + std::to_string(c) + "] is not finite");
  }
  if (!field.empty() && field != "speed") {
    vtkDataArray* a = cell_array(field.c_str(), 1);
    frame.field.resize(std::size_t(cells));
    for (vtkIdType c = 0; c < cells; ++c) {
      frame.field[std::size_t(c)] = a->GetComponent(c, 0);
      if (!std::isfinite(frame.field[std::size_t(c)]))
        refuse(path, "cell array '" + field + "' [" + std::to_string(c) + "] is not finite");
    }
    frame.field_name = field;
  }
  return frame;
}

double interpolate_cells(const FluidFrame& frame, const std::vector<double>& values, const Eigen::Vector3d& point) {
  int i0[3];
  double w[3];
  for (int k = 0; k < 3; ++k) {
    const double s = (point[k] - frame.lower[k]) / frame.h - 0.5;  // in cell-centre units
    const int n = frame.n[std::size_t(k)];
    const double clamped = std::clamp(s, 0.0, double(n - 1));
    i0[k] = std::min(int(std::floor(clamped)), std::max(n - 2, 0));
    w[k] = n > 1 ? clamped - i0[k] : 0.0;
  }
  double sum = 0;
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    const int i = std::min(i0[0] + di, frame.n[0] - 1), j = std::min(i0[1] + dj, frame.n[1] - 1),
              k = std::min(i0[2] + dk, frame.n[2] - 1);
    const double weight = (di ? w[0] : 1 - w[0]) * (dj ? w[1] : 1 - w[1]) * (dk ? w[2] : 1 - w[2]);
    sum += weight * values[std::size_t(frame.index(i, j, k))];
  }
  return sum;
}

}  // namespace gisim::solver::render
