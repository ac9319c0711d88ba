#pragma once
// The output of a run folder as frames a picture can draw: the .pvd series of its bodies,
// its fluid interface and its fluid fields, matched by time, and readers for the fluid's
// files (untrusted input: counts, ids and finiteness are checked). SI units throughout.
#include <array>
#include <string>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"
#include "libsolver/io/wall_view.hpp"

namespace gisim::solver::render {

/// The series of one run folder: each body's <name>.pvd (every .pvd but run, fields and
/// surface, by name), surface.pvd and fields.pvd, each entry's file resolved in the folder.
struct RunFrames {
  std::string run_dir;
  std::vector<std::string> body_names;
  std::vector<std::vector<StructureFrameFile>> bodies;  ///< per body, in its .pvd's order
  std::vector<StructureFrameFile> surfaces, fields;     ///< empty when the run wrote none
  std::string body_pvd(std::size_t i) const;            ///< <run_dir>/<name>.pvd
};

/// Reads the series of `run_dir`. Throws core::InputError "RUN_DIR: ..." when it is not a folder
/// or holds no series, or a .pvd is malformed (see read_series_index).
RunFrames find_run_frames(const std::string& run_dir);

/// The times to draw [s]: with `requested` empty, every entry of the first series (the first
/// body's, else the fields', else the interface's); otherwise, for each requested time, the
/// nearest entry of that series (repeats dropped), in increasing order.
std::vector<double> frame_times(const RunFrames& frames, const std::vector<double>& requested);

/// The file of `series` nearest `time` (the earlier on a tie); "" when the series is empty.
std::string nearest_file(const std::vector<StructureFrameFile>& series, double time);

/// A triangulated surface (the zero level set), positions [m].
struct SurfaceMesh {
  geom::Points3 points;
  std::vector<std::array<int, 3>> triangles;
};

/// Reads a .vtp of triangles (VTK XML PolyData, as io/vtk_output writes the interface). An
/// empty surface (no interface left in the box) is allowed. Throws core::InputError "PATH: ..."
/// for a malformed file, non-finite points, a cell that is not a triangle or ids out of range.
SurfaceMesh read_surface_vtp(const std::string& path);

/// One fluid frame: a box of n[0] x n[1] x n[2] cubic cells of size h from `lower`, cell values
/// with x fastest. `speed` is |velocity| [m/s]; `field` the named slice field (empty if none).
struct FluidFrame {
  double time = 0;
  std::array<int, 3> n{0, 0, 0};
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();
  double h = 0;
  std::vector<double> speed, field;
  std::string field_name;
  Eigen::Vector3d upper() const { return lower + h * Eigen::Vector3d(n[0], n[1], n[2]); }
  long index(int i, int j, int k) const { return i + long(n[0]) * (j + long(n[1]) * k); }
};

/// Reads a fields .vti (VTK XML ImageData with cell arrays, as io/vtk_output writes it): the
/// speed from the cell array "velocity" and, unless `field` is "" or "speed", that cell array
/// (density, pressure, level_set). Throws core::InputError "PATH: ..." for a malformed file, a
/// box of more than 10^9 cells, a spacing that is not one positive cube size, a missing array or
/// a wrong count, or a non-finite value.
FluidFrame read_fluid_frame(const std::string& path, const std::string& field);

/// The cell-centred `values` of `frame` at `point` [m], trilinear between cell centres and
/// constant beyond the outer centres.
double interpolate_cells(const FluidFrame& frame, const std::vector<double>& values, const Eigen::Vector3d& point);

}  // namespace gisim::solver::render
