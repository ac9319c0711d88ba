#pragma once
// Writing any VTK XML file (.vtu, .vtp, .vti) the way every gisim output is written: binary
// appended, LZ4-compressed, through core::write_file_atomically.
// For library .cpp files that already use VTK; the header itself names no VTK type but this one.

#include <string>

class vtkXMLWriter;

namespace gisim::geom {

/// Writes `writer`'s input (set by the caller) to `path` atomically. Throws std::runtime_error
/// naming the path when VTK fails (its return value or its error code, which alone reports a
/// full disk); nothing is left at `path` or its temporary name then.
void write_vtk_xml_atomically(vtkXMLWriter* writer, const std::string& path);

}  // namespace gisim::geom
