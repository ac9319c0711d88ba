#pragma once
// Untrusted VTK XML files (a run's frames read back by report and render tools): VTK 9.1's XML
// readers crash instead of failing on a piece without a PointData element, on two arrays of one
// name in a data element and on an array type they do not know (see libgeom/io/vtu_io.cpp), so
// a file is parsed and checked against a whitelist before a reader sees it. Only for .cpp files
// that use VTK.
#include <vtkCommand.h>

#include <string>
#include <vector>

namespace gisim::solver {

/// The bytes of the regular file `path`. Throws core::InputError "PATH: ..." when it is missing,
/// not a regular file or cannot be read.
std::string read_whole_file(const std::string& path);

/// Reads `path` whole and checks it: a VTK XML file of `type` ("UnstructuredGrid", "PolyData",
/// "ImageData") with one Piece holding PointData and CellData elements, each attribute of
/// `counts` ("NumberOfPoints", ...) a whole number in [min_count, 10^8], numeric arrays only,
/// array names unique per element. Returns the text for a reader's input string. Throws
/// core::InputError "PATH: what is wrong".
std::string read_checked_vtk_xml(const std::string& path, const std::string& type,
                                 const std::vector<std::string>& counts, long long min_count);

/// Keeps the first VTK error or warning of the object it observes as one line (VTK prints
/// several lines on stderr unless an observer takes them).
class VtkErrorText : public vtkCommand {
 public:
  static VtkErrorText* New() { return new VtkErrorText; }
  void Execute(vtkObject*, unsigned long, void* data) override;
  std::string text;
};

}  // namespace gisim::solver
