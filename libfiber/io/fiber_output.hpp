#pragma once
// What fiber-assign writes besides the fiber mesh (io/fiber_mesh_file.hpp): the JSON quality
// report and two optional ParaView files (fiber line glyphs, guide curves).

#include <nlohmann/json.hpp>
#include <string>

#include "libfiber/assign/fiber_assign.hpp"
#include "libgeom/io/planes_file.hpp"

namespace gisim::fiber {

/// The quality report (format "gisim-fiber-report", version 1): per layer element counts, unit
/// error, axis / wall-normal / neighbour angle statistics [deg], fallbacks; per plane element
/// counts; overlap count; guide-curve lengths. Angles in degrees, lengths in metres.
nlohmann::json fiber_report(const FiberField& field, const geom::PlanesFile& planes, const FiberParams& params);

/// Writes a .vtp with one line cell per fibered element, centred on its centroid, of length
/// `glyph_length` [m], with cell fields "fiber_kind" and "layer". Atomic (temporary + rename).
void write_fiber_lines(const std::string& path, const FiberField& field, const geom::TetMesh& mesh,
                       double glyph_length);

/// Writes a .vtp with one polyline per guide curve (its samples) and a point field "tangent".
void write_guide_curves(const std::string& path, const std::vector<GuideCurve>& curves);

}  // namespace gisim::fiber
