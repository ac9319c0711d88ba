#pragma once
// Writing any VTK XML file (.vtu, .vtp, .vti) the way every gisim output is written: binary
// appended and compressed, through core::write_file_atomically. zlib is what every VTK reader
// (ParaView, meshio and the Python ecosystem) opens; LZ4 is what ParaView opens and is about 8x
// faster to write (a 128^3 field frame: 0.42 s against 3.3 s), for large grids.
// For library .cpp files that already use VTK; the header itself names no VTK type but this one.

#include <string>

class vtkXMLWriter;

namespace gisim::geom {

enum class VtkCompression { ZLib, LZ4, None };
/// "zlib", "lz4", "none" (the case-file spelling).
std::string to_string(VtkCompression compression);

/// Writes `writer`'s input (set by the caller) to `path` atomically. Throws std::runtime_error
/// naming the path when VTK fails (its return value or its error code, which alone reports a
/// full disk); nothing is left at `path` or its temporary name then.
void write_vtk_xml_atomically(vtkXMLWriter* writer, const std::string& path, VtkCompression compression);

}  // namespace gisim::geom
