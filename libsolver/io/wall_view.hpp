#pragma once
// The wall of a run as a picture: the boundary triangles of one structure frame (the .vtu of
// structure/structure_output.hpp, on the deformed positions) with one cell value each (lambda,
// the contracting ring), as a text file that gnuplot draws with "splot ... with pm3d".
#include <Eigen/Core>
#include <string>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"
#include "libsolver/structure/boundary_faces.hpp"

namespace gisim::solver {

struct StructureFrameFile {
  double time = 0;   ///< [s], as the .pvd lists it
  std::string path;  ///< the frame's .vtu
};

/// The entries of a .pvd time series (`what` names an entry in messages: "structure frame"),
/// in file order, each file resolved against the .pvd's folder. Throws core::InputError
/// "PATH: ..." when the .pvd cannot be read or lists no entry, or an entry has a time that is
/// not a finite number or a file that is not a plain name in the .pvd's folder.
std::vector<StructureFrameFile> read_series_index(const std::string& pvd, const std::string& what);

/// The entry of RUN_DIR/structure.pvd nearest `time` [s] (the earlier one on a tie). Throws
/// core::InputError "PATH: ..." when the .pvd cannot be read or lists no frame, or an entry has
/// a time that is not a finite number or a file that is not a plain name in RUN_DIR.
StructureFrameFile nearest_structure_frame(const std::string& run_dir, double time);

/// The cell arrays a wall view can show.
const std::vector<std::string>& wall_view_fields();

struct WallView {
  double time = 0;                   ///< the frame's TimeValue [s]
  std::string field;                 ///< the field shown
  geom::Points3 points;              ///< N x 3 deformed positions [m]
  std::vector<StructureFace> faces;  ///< boundary faces of the tets, outward, each with its tet
  Eigen::VectorXd value;             ///< per face, `field` of its tet (speed: its nodes' mean)
};

/// Reads a structure frame as untrusted input: a VTK XML unstructured grid of one piece,
/// 1..10^8 points and cells, finite coordinates, linear tets with node ids in range, a
/// finite TimeValue and a finite scalar cell array `field` (one of wall_view_fields()) of one
/// value per cell, or for "speed" a finite point array "velocity" of one vector per point. Throws core::InputError
/// "PATH: what is wrong" (one line) otherwise; VTK's own error messages come back in it instead of on stderr.
WallView read_wall_view(const std::string& vtu_path, const std::string& field);

/// Writes `view` for gnuplot: '#' comment lines (source, "# time_s T", field, triangle
/// count), then per triangle a b c the 2 x 2 patch "a, b, blank line, c, c" of lines
/// "x y z value" ([m], 10 significant digits) and two blank lines, so that
/// "splot FILE using 1:2:3:4 with pm3d" draws each triangle in its own colour (gnuplot 5.4's
/// "with polygons" takes no colour per polygon).
void write_wall_view_dat(const std::string& path, const WallView& view, const std::string& source);

}  // namespace gisim::solver
