#include "libgeom/io/vtk_xml_file.hpp"

#include <vtkErrorCode.h>
#include <vtkXMLWriter.h>

#include <stdexcept>

#include "libgeom/core/atomic_file.hpp"

namespace gisim::geom {

std::string to_string(VtkCompression compression) {
  switch (compression) {
    case VtkCompression::ZLib:
      return "zlib";
    case VtkCompression::LZ4:
      return "lz4";
    case VtkCompression::None:
      return "none";
  }
  return "zlib";
}

void write_vtk_xml_atomically(vtkXMLWriter* writer, const std::string& path, VtkCompression compression) {
  core::write_file_atomically(path, [&](const std::string& temporary) {
    writer->SetFileName(temporary.c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    switch (compression) {
      case VtkCompression::ZLib:
        writer->SetCompressorTypeToZLib();
        break;
      case VtkCompression::LZ4:
        writer->SetCompressorTypeToLZ4();
        break;
      case VtkCompression::None:
        writer->SetCompressorTypeToNone();
        break;
    }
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
