#pragma once
// A structural check of a .msh file before Gmsh parses it: Gmsh 4.8's own parser dereferences
// null pointers or allocates declared counts on some malformed files without printing an error.

#include <string>

namespace gisim::geom {

/// Reads `path` (ASCII MSH 4.1 or 2.2) once, in time linear in its size, and throws
/// std::runtime_error "PATH: line N: what is wrong (what is allowed)" at the first thing that is
/// not a well-formed mesh of known sections: wrong format line, binary data, unclosed or unknown
/// section, a count larger than the rest of the file can hold, a physical or entity dimension
/// outside 0..3, a node tag outside its declared range or repeated, an element of an unknown
/// type or naming a node that $Nodes does not hold, a number that does not parse or is not finite.
void precheck_msh(const std::string& path);

}  // namespace gisim::geom
