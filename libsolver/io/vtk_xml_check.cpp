#include "libsolver/io/vtk_xml_check.hpp"

#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "libgeom/core/json_reader.hpp"

namespace gisim::solver {
namespace {

constexpr long long kMaxCount = 100'000'000;

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw core::InputError(path + ": " + what);
}

void check_schema(vtkXMLDataElement* root, const std::string& path, const std::string& type,
                  const std::vector<std::string>& counts, long long min_count) {
  if (root->GetName() == nullptr || std::string(root->GetName()) != "VTKFile" ||
      root->GetAttribute("type") == nullptr || std::string(root->GetAttribute("type")) != type)
    refuse(path, "not a VTK XML " + type + " file (VTKFile type=\"" + type + "\")");
  vtkXMLDataElement* data = root->FindNestedElementWithName(type.c_str());
  if (data == nullptr) refuse(path, "no " + type + " element");
  int pieces = 0;
  for (int i = 0; i < data->GetNumberOfNestedElements(); ++i)
    pieces += std::string(data->GetNestedElement(i)->GetName()) == "Piece";
  if (pieces != 1) refuse(path, std::to_string(pieces) + " pieces; a frame has 1");
  vtkXMLDataElement* piece = data->FindNestedElementWithName("Piece");
  if (piece->FindNestedElementWithName("PointData") == nullptr ||
      piece->FindNestedElementWithName("CellData") == nullptr)
    refuse(path, "the piece needs PointData and CellData elements");
  for (const std::string& count : counts) {
    const char* v = piece->GetAttribute(count.c_str());
    char* end = nullptr;
    const long long n = v ? std::strtoll(v, &end, 10) : -1;
    if (v == nullptr || end == v || *end != '\0' || n < min_count || n > kMaxCount)
      refuse(path, "Piece " + count + " = " + (v ? v : "(none)") + ": allowed " + std::to_string(min_count) + ".." +
                       std::to_string(kMaxCount));
  }
  static const std::set<std::string> numeric = {"Int8",  "UInt8",  "Int16",  "UInt16",  "Int32",
                                                "Int64", "UInt32", "UInt64", "Float32", "Float64"};
  std::vector<vtkXMLDataElement*> todo{root};
  while (!todo.empty()) {
    vtkXMLDataElement* e = todo.back();
    todo.pop_back();
    std::set<std::string> names;
    for (int i = 0; i < e->GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement* a = e->GetNestedElement(i);
      const std::string kind = a->GetName() ? a->GetName() : "";
      if (kind == "DataArray" || kind == "Array") {
        const char* array_type = a->GetAttribute("type");
        if (array_type == nullptr || !numeric.count(array_type))
          refuse(path, kind + " of type '" + (array_type ? array_type : "(none)") +
                           "'; allowed Int8..UInt64, Float32, Float64");
        const char* name = a->GetAttribute("Name");
        if (name != nullptr && !names.insert(name).second)
          refuse(path,
                 "two arrays named '" + std::string(name) + "' in one " + (e->GetName() ? e->GetName() : "element"));
      }
      todo.push_back(a);
    }
  }
}

}  // namespace

void VtkErrorText::Execute(vtkObject*, unsigned long, void* data) {
  if (!text.empty() || data == nullptr) return;
  std::string t = static_cast<const char*>(data);
  // "ERROR: In FILE, line N\nClass (0x...): message\n\n": keep the message.
  const std::size_t colon = t.find("): ");
  if (colon != std::string::npos) t = t.substr(colon + 3);
  std::replace(t.begin(), t.end(), '\n', ' ');
  while (!t.empty() && t.back() == ' ') t.pop_back();
  text = t.empty() ? "VTK reported an error" : t;
}

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) refuse(path, "file does not exist or is not a regular file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) refuse(path, "cannot read the file");
  return text.str();
}

std::string read_checked_vtk_xml(const std::string& path, const std::string& type,
                                 const std::vector<std::string>& counts, long long min_count) {
  const std::string content = read_whole_file(path);
  vtkNew<vtkXMLDataParser> parser;
  vtkNew<VtkErrorText> errors;
  parser->AddObserver(vtkCommand::ErrorEvent, errors);
  parser->AddObserver(vtkCommand::WarningEvent, errors);
  std::istringstream stream(content);
  parser->SetStream(&stream);
  if (!parser->Parse() || parser->GetRootElement() == nullptr)
    refuse(path, "not a valid VTK XML file" + (errors->text.empty() ? std::string() : " (" + errors->text + ")"));
  check_schema(parser->GetRootElement(), path, type, counts, min_count);
  return content;
}

}  // namespace gisim::solver
