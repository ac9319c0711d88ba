#include "libgeom/io/vtu_io.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "libgeom/io/vtk_xml_file.hpp"

namespace gisim::geom {

const Eigen::VectorXi* CellFields::find_int(const std::string& name) const {
  for (const auto& [n, v] : ints)
    if (n == name) return &v;
  return nullptr;
}

const Eigen::MatrixXd* CellFields::find_real(const std::string& name) const {
  for (const auto& [n, v] : reals)
    if (n == name) return &v;
  return nullptr;
}

namespace {

// VTK 9.1's XML reader names the piece's PointData element when it reports a cell array it
// cannot read (too short, unparsable), and dereferences null for a piece without one: the
// process crashes instead of the read failing. Every piece that has CellData but no PointData
// gets an empty one. Offsets into appended data count from the AppendedData section, which
// starts after every piece, so they are not moved.
std::string with_point_data_elements(std::string text) {
  static const std::string empty_point_data = "<PointData></PointData>";
  std::size_t end = text.find("<AppendedData");
  if (end == std::string::npos) end = text.size();
  for (std::size_t piece = text.find("<Piece"); piece < end;) {
    const std::size_t next = std::min(text.find("<Piece", piece + 1), end);
    const std::size_t cell_data = text.find("<CellData", piece);
    if (cell_data < next && text.substr(piece, next - piece).find("<PointData") == std::string::npos) {
      text.insert(cell_data, empty_point_data);
      end += empty_point_data.size();
      piece = next + empty_point_data.size();
    } else {
      piece = next;
    }
  }
  return text;
}

// VTK 9.1 also crashes on two arrays of one name in a PointData, CellData or FieldData element
// (the second replaces the first, and the reader then reads into an array that is not there),
// on an array whose type it does not know (it creates none and uses it) and on an ASCII string
// array longer than it says. Checked on the parsed XML before VTK's reader sees the file.
void check_arrays(vtkXMLDataElement* element, const std::string& path) {
  static const std::set<std::string> types = {"Int8",  "UInt8",  "Int16",   "UInt16",  "Int32", "UInt32",
                                              "Int64", "UInt64", "Float32", "Float64", "String"};
  const std::string name = element->GetName() ? element->GetName() : "";
  const bool holds_arrays = name == "PointData" || name == "CellData" || name == "FieldData";
  std::set<std::string> seen;
  for (int i = 0; i < element->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* nested = element->GetNestedElement(i);
    const std::string kind = nested->GetName() ? nested->GetName() : "";
    if (kind == "DataArray" || kind == "Array") {
      const char* type = nested->GetAttribute("type");
      if (type == nullptr || !types.count(type))
        throw std::runtime_error(path + ": " + kind + " of type '" + (type ? type : "(none)") +
                                 "'; allowed Int8..UInt64, Float32, Float64, String");
      // An ASCII string array with more strings than NumberOfTuples makes VTK 9.1 write past the
      // array; VTK reads an array of a missing or unknown format as ASCII. Each string is its
      // character codes ended by 0.
      const char* format = nested->GetAttribute("format");
      const bool binary = format != nullptr && (std::string(format) == "binary" || std::string(format) == "appended");
      if (std::string(type) == "String" && !binary) {
        std::istringstream codes(nested->GetCharacterData() ? nested->GetCharacterData() : "");
        long strings = 0;
        for (std::string code; codes >> code;) strings += code == "0";
        const char* tuples = nested->GetAttribute("NumberOfTuples");
        if (tuples == nullptr || std::to_string(strings) != tuples)
          throw std::runtime_error(path + ": string array holds " + std::to_string(strings) +
                                   " strings; NumberOfTuples says " + (tuples ? tuples : "(none)"));
      }
    }
    if (holds_arrays) {
      const char* array = nested->GetAttribute("Name");
      if (array != nullptr && !seen.insert(array).second)
        throw std::runtime_error(path + ": " + name + " holds two arrays named '" + array + "'");
    }
    check_arrays(nested, path);
  }
}

// Without "layer_names" every id up to the largest gets a generated name: a corrupt id must not
// ask for billions of them.
constexpr int kMaxUnnamedLayer = 65535;

}  // namespace

void write_vtu(const std::string& path, const TetMesh& mesh, const CellFields& fields) {
  const long m = mesh.tets.rows();
  // Only the nodes the tets use, in the mesh's order: a mesh's surface-only nodes (the interior
  // of the cavity_end disc) would be unconnected points here.
  std::vector<vtkIdType> id_of(static_cast<std::size_t>(mesh.nodes.rows()), -1);
  for (long e = 0; e < m; ++e)
    for (int k = 0; k < 4; ++k) {
      const int node = mesh.tets(e, k);
      if (node < 0 || node >= mesh.nodes.rows())
        throw std::runtime_error(path + ": tet " + std::to_string(e) + " has node index " + std::to_string(node) +
                                 ", allowed 0.." + std::to_string(mesh.nodes.rows() - 1));
      id_of[static_cast<std::size_t>(node)] = 0;
    }
  vtkIdType used = 0;
  for (auto& id : id_of)
    if (id == 0) id = used++;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(used);
  for (long i = 0; i < mesh.nodes.rows(); ++i)
    if (id_of[static_cast<std::size_t>(i)] >= 0)
      points->SetPoint(id_of[static_cast<std::size_t>(i)], mesh.nodes(i, 0), mesh.nodes(i, 1), mesh.nodes(i, 2));

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->Allocate(m);
  for (long e = 0; e < m; ++e) {
    vtkIdType ids[4];
    for (int k = 0; k < 4; ++k) ids[k] = id_of[static_cast<std::size_t>(mesh.tets(e, k))];
    grid->InsertNextCell(VTK_TETRA, 4, ids);
  }

  auto add_int = [&](const std::string& name, const Eigen::VectorXi& values) {
    if (values.size() != m)
      throw std::runtime_error(path + ": cell field '" + name + "' has " + std::to_string(values.size()) +
                               " values for " + std::to_string(m) + " cells");
    vtkNew<vtkIntArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfValues(m);
    for (long e = 0; e < m; ++e) a->SetValue(e, values(e));
    grid->GetCellData()->AddArray(a);
  };
  add_int("layer", mesh.tet_region);
  for (const auto& [name, values] : fields.ints) add_int(name, values);
  for (const auto& [name, values] : fields.reals) {
    if (values.rows() != m)
      throw std::runtime_error(path + ": cell field '" + name + "' has " + std::to_string(values.rows()) +
                               " rows for " + std::to_string(m) + " cells");
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfComponents(static_cast<int>(values.cols()));
    a->SetNumberOfTuples(m);
    for (long e = 0; e < m; ++e)
      for (long k = 0; k < values.cols(); ++k) a->SetComponent(e, static_cast<int>(k), values(e, k));
    grid->GetCellData()->AddArray(a);
  }
  vtkNew<vtkStringArray> names;
  names->SetName("layer_names");
  for (const auto& n : mesh.region_names) names->InsertNextValue(n);
  grid->GetFieldData()->AddArray(names);

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  // Meshes are small: zlib, which every VTK reader opens (meshio too), costs little here.
  write_vtk_xml_atomically(writer, path, VtkCompression::ZLib);
}

TetMesh read_vtu(const std::string& path, CellFields& fields) {
  std::error_code ec;  // an over-long name or a symlink loop is an answer, not an exception
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(
        path + ": file does not exist or is not a regular file" +
        (ec && ec != std::errc::no_such_file_or_directory ? " (" + ec.message() + ")" : std::string()));
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a VTK XML unstructured grid");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error(path + ": cannot read the file");
  const std::string content = with_point_data_elements(text.str());
  {
    std::istringstream stream(content);
    vtkNew<vtkXMLDataParser> parser;
    parser->SetStream(&stream);
    if (!parser->Parse() || parser->GetRootElement() == nullptr)
      throw std::runtime_error(path + ": not a valid VTK XML file");
    check_arrays(parser->GetRootElement(), path);
  }
  reader->ReadFromInputStringOn();
  reader->SetInputString(content);
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (grid == nullptr || grid->GetNumberOfCells() == 0) throw std::runtime_error(path + ": no cells");

  TetMesh mesh;
  const long n = grid->GetNumberOfPoints();
  const long m = grid->GetNumberOfCells();
  mesh.nodes.resize(n, 3);
  for (long i = 0; i < n; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    mesh.nodes.row(i) << p[0], p[1], p[2];
  }
  mesh.tets.resize(m, 4);
  for (long e = 0; e < m; ++e) {
    if (grid->GetCellType(e) != VTK_TETRA)
      throw std::runtime_error(path + ": cell " + std::to_string(e) + " has VTK type " +
                               std::to_string(grid->GetCellType(e)) + "; only tetrahedra (10) are allowed");
    vtkIdType npts = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(e, npts, ids);
    if (npts != 4)
      throw std::runtime_error(path + ": cell " + std::to_string(e) + " is a tetrahedron with " + std::to_string(npts) +
                               " points; it needs 4");
    for (int k = 0; k < 4; ++k) mesh.tets(e, k) = static_cast<int>(ids[k]);
  }

  vtkCellData* cd = grid->GetCellData();
  bool have_layer = false;
  for (int a = 0; a < cd->GetNumberOfArrays(); ++a) {
    vtkDataArray* arr = cd->GetArray(a);
    if (arr == nullptr || arr->GetName() == nullptr) continue;
    const std::string name = arr->GetName();
    if (arr->GetNumberOfTuples() != m)
      throw std::runtime_error(path + ": cell array '" + name + "' has the wrong length");
    if (arr->IsA("vtkIntArray") && arr->GetNumberOfComponents() == 1) {
      Eigen::VectorXi v(m);
      for (long e = 0; e < m; ++e) v(e) = static_cast<int>(arr->GetComponent(e, 0));
      if (name == "layer") {
        mesh.tet_region = v;
        have_layer = true;
      } else {
        fields.ints.emplace_back(name, v);
      }
    } else {
      Eigen::MatrixXd v(m, arr->GetNumberOfComponents());
      for (long e = 0; e < m; ++e)
        for (int k = 0; k < arr->GetNumberOfComponents(); ++k) v(e, k) = arr->GetComponent(e, k);
      fields.reals.emplace_back(name, v);
    }
  }
  if (!have_layer) throw std::runtime_error(path + ": missing int cell field 'layer'");
  auto* names = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray("layer_names"));
  if (names != nullptr)
    for (vtkIdType i = 0; i < names->GetNumberOfValues(); ++i) mesh.region_names.push_back(names->GetValue(i));
  else if (mesh.tet_region.maxCoeff() > kMaxUnnamedLayer)
    throw std::runtime_error(path + ": layer id " + std::to_string(mesh.tet_region.maxCoeff()) +
                             " without a 'layer_names' array; allowed 0.." + std::to_string(kMaxUnnamedLayer));
  else
    for (int r = 0; r <= mesh.tet_region.maxCoeff(); ++r) mesh.region_names.push_back("layer_" + std::to_string(r));
  mesh.tri_surface.resize(0);
  validate_tet_mesh(mesh, path);
  orient_tets(mesh, path);
  return mesh;
}

}  // namespace gisim::geom
