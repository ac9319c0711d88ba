#include "libsolver/io/wall_view.hpp"

#include "libsolver/io/vtk_xml_check.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "libgeom/core/atomic_file.hpp"
#include "libgeom/core/json_reader.hpp"

namespace gisim::solver {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw core::InputError(path + ": " + what);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// A whole string as a finite double (std::stod accepts "1.5abc" and throws on "abc").
bool parse_finite(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno == 0 && std::isfinite(v);
}

}  // namespace

std::vector<StructureFrameFile> read_series_index(const std::string& pvd, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(pvd, ec)) refuse(pvd, "cannot read the file (a run writes it with its first " + what + ")");
  const std::string text = read_whole_file(pvd);
  // By hand, not with std::regex: libstdc++'s matcher recurses per character and overflows
  // the stack on a long line.
  auto attribute = [&](const std::string& tag, const std::string& name, std::string& value) {
    for (std::size_t at = tag.find(name + "=\""); at != std::string::npos; at = tag.find(name + "=\"", at + 1)) {
      if (at == 0 || !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
      const std::size_t begin = at + name.size() + 2, close = tag.find('"', begin);
      if (close == std::string::npos) return false;
      value = tag.substr(begin, close - begin);
      return true;
    }
    return false;
  };
  const fs::path folder = fs::path(pvd).parent_path();
  std::vector<StructureFrameFile> frames;
  long line = 1;
  std::size_t counted = 0;
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1)) {
    line += std::count(text.begin() + long(counted), text.begin() + long(at), '\n');
    counted = at;
    const std::string where = "line " + std::to_string(line);
    const std::size_t close = text.find('>', at);
    const std::string tag = text.substr(at, close == std::string::npos ? std::string::npos : close - at);
    std::string time_text, file;
    if (!attribute(tag, "timestep", time_text) || !attribute(tag, "file", file))
      refuse(pvd, where + ": a DataSet needs timestep=\"...\" and file=\"...\"");
    double t = 0;
    if (!parse_finite(time_text, t)) refuse(pvd, where + ": timestep \"" + time_text + "\" is not a finite number");
    if (file.empty() || file == "." || file == ".." || fs::path(file).filename().string() != file)
      refuse(pvd, where + ": file \"" + file + "\" is not a file name in the run folder");
    frames.push_back({t, (folder / file).string()});
  }
  if (frames.empty()) refuse(pvd, "lists no " + what);
  return frames;
}

StructureFrameFile nearest_structure_frame(const std::string& run_dir, double time) {
  if (!std::isfinite(time)) throw core::InputError("option '--time' = " + num(time) + ": a finite time [s]");
  const auto frames = read_series_index((fs::path(run_dir) / "structure.pvd").string(), "structure frame");
  StructureFrameFile best = frames.front();
  for (const StructureFrameFile& f : frames)
    if (std::abs(f.time - time) < std::abs(best.time - time)) best = f;
  return best;
}

const std::vector<std::string>& wall_view_fields() {
  static const std::vector<std::string> fields = {"lambda", "J", "fiber_stretch", "speed"};
  return fields;
}

WallView read_wall_view(const std::string& path, const std::string& field) {
  const auto& allowed = wall_view_fields();
  if (std::find(allowed.begin(), allowed.end(), field) == allowed.end())
    throw core::InputError("option '--field' = " + field + ": allowed lambda, J, fiber_stretch, speed");
  const std::string content = read_checked_vtk_xml(path, "UnstructuredGrid", {"NumberOfPoints", "NumberOfCells"}, 1);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  vtkNew<VtkErrorText> errors;
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->AddObserver(vtkCommand::WarningEvent, errors);
  reader->ReadFromInputStringOn();
  reader->SetInputString(content);
  reader->Update();
  if (!errors->text.empty()) refuse(path, errors->text);
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (grid == nullptr || grid->GetPoints() == nullptr) refuse(path, "no points");
  const vtkIdType n = grid->GetNumberOfPoints(), m = grid->GetNumberOfCells();
  if (n < 1 || m < 1)
    refuse(path, std::to_string(n) + " points and " + std::to_string(m) + " cells; both must be >= 1");

  WallView view;
  view.field = field;
  vtkDataArray* tv = grid->GetFieldData() ? grid->GetFieldData()->GetArray("TimeValue") : nullptr;
  if (tv == nullptr || tv->GetNumberOfTuples() != 1 || tv->GetNumberOfComponents() != 1)
    refuse(path, "field data 'TimeValue' must hold one number (the frame's time)");
  view.time = tv->GetComponent(0, 0);
  if (!std::isfinite(view.time)) refuse(path, "field data 'TimeValue' = " + num(view.time) + ": a finite time [s]");

  view.points.resize(n, 3);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k]))
        refuse(path, "point " + std::to_string(i) + " has a non-finite coordinate " + num(p[k]));
      view.points(i, k) = p[k];
    }
  }
  geom::Tets tets(m, 4);
  for (vtkIdType e = 0; e < m; ++e) {
    vtkIdType npts = 0;
    const vtkIdType* ids = nullptr;
    if (grid->GetCellType(e) != VTK_TETRA)
      refuse(path, "cell " + std::to_string(e) + " has VTK type " + std::to_string(grid->GetCellType(e)) +
                       "; only tetrahedra (10) are allowed");
    grid->GetCellPoints(e, npts, ids);
    if (npts != 4) refuse(path, "cell " + std::to_string(e) + " has " + std::to_string(npts) + " points; a tet has 4");
    for (int k = 0; k < 4; ++k) {
      if (ids[k] < 0 || ids[k] >= n)
        refuse(path, "cell " + std::to_string(e) + " has point id " + std::to_string(ids[k]) + ", allowed 0.." +
                         std::to_string(n - 1));
      tets(e, k) = int(ids[k]);
    }
  }
  try {
    view.faces = boundary_faces(view.points, tets);
  } catch (const std::runtime_error& e) {
    refuse(path, e.what());
  }
  view.value.resize(Eigen::Index(view.faces.size()));
  if (field == "speed") {
    // A face's speed is the mean of its three nodes' |velocity|: the structure's velocity lives
    // on the nodes.
    vtkDataArray* velocity = grid->GetPointData()->GetArray("velocity");
    if (velocity == nullptr) refuse(path, "no point array 'velocity'");
    if (velocity->GetNumberOfComponents() != 3 || velocity->GetNumberOfTuples() != n)
      refuse(path, "point array 'velocity' has " + std::to_string(velocity->GetNumberOfTuples()) + " x " +
                       std::to_string(velocity->GetNumberOfComponents()) + " values; allowed " + std::to_string(n) +
                       " x 3 (one vector per point)");
    Eigen::VectorXd speed(n);
    for (vtkIdType i = 0; i < n; ++i) {
      double v[3];
      velocity->GetTuple(i, v);
      speed(i) = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!std::isfinite(speed(i))) refuse(path, "point array 'velocity' [" + std::to_string(i) + "] is not finite");
    }
    for (std::size_t f = 0; f < view.faces.size(); ++f) {
      const auto& v = view.faces[f].nodes;
      view.value(Eigen::Index(f)) = (speed(v[0]) + speed(v[1]) + speed(v[2])) / 3;
    }
    return view;
  }
  vtkDataArray* values = grid->GetCellData()->GetArray(field.c_str());
  if (values == nullptr) refuse(path, "no cell array '" + field + "'");
  if (values->GetNumberOfComponents() != 1 || values->GetNumberOfTuples() != m)
    refuse(path, "cell array '" + field + "' has " + std::to_string(values->GetNumberOfTuples()) + " x " +
                     std::to_string(values->GetNumberOfComponents()) + " values; allowed " + std::to_string(m) +
                     " x 1 (one per cell)");
  for (vtkIdType e = 0; e < m; ++e)
    if (!std::isfinite(values->GetComponent(e, 0)))
      refuse(path, "cell array '" + field + "' [" + std::to_string(e) + "] = " + num(values->GetComponent(e, 0)) +
                       ": a finite number");
  for (std::size_t f = 0; f < view.faces.size(); ++f)
    view.value(Eigen::Index(f)) = values->GetComponent(view.faces[f].tet, 0);
  return view;
}

void write_wall_view_dat(const std::string& path, const WallView& view, const std::string& source) {
  core::write_atomically(path, [&](std::ostream& out) {
    out << "# gisim wall-view: the boundary triangles of " << source << "\n# time_s " << num(view.time) << "\n# field "
        << view.field << "\n# triangles " << view.faces.size() << "\n# x_m y_m z_m " << view.field
        << " (a triangle a b c as the 2 x 2 pm3d patch a b / c c)\n";
    char line[128];
    for (std::size_t f = 0; f < view.faces.size(); ++f) {
      const std::array<int, 3>& n = view.faces[f].nodes;
      for (int node : {n[0], n[1], -1, n[2], n[2]}) {
        if (node < 0) {
          out << '\n';
          continue;
        }
        std::snprintf(line, sizeof line, "%.10g %.10g %.10g %.10g\n", view.points(node, 0), view.points(node, 1),
                      view.points(node, 2), view.value(Eigen::Index(f)));
        out << line;
      }
      out << "\n\n";
    }
  });
}

}  // namespace gisim::solver
