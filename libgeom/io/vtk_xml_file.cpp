#include "libgeom/io/vtk_xml_file.hpp"

#include <vtkErrorCode.h>
#include <vtkXMLWriter.h>

#include <stdexcept>

#include "libgeom/core/atomic_file.hpp"

namespace gisim::geom {

void write_vtk_xml_atomically(vtkXMLWriter* writer, const std::string& path) {
  core::write_file_atomically(path, [&](const std::string& temporary) {
    writer->SetFileName(temporary.c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToLZ4();  // zlib dominated output time on large grids and meshes
    // VTK 9.1's Write() returns 1 even when the disk filled up; only the error code says so.
    const int ok = writer->Write();
    const unsigned long error = writer->GetErrorCode();
    if (ok != 1 || error != vtkErrorCode::NoError)
      throw std::runtime_error(path + ": VTK XML writer failed" +
                               (error != vtkErrorCode::NoError
                                    ? std::string(": ") + vtkErrorCode::GetStringFromErrorCode(error)
                                    : std::string()));
  });
}

}  // namespace gisim::geom
