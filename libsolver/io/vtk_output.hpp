#pragma once
// ParaView-ready output: VTK XML image data (.vti) of the cell fields, the zero level
// set as a triangulated surface (.vtp), and a .pvd index over time. Every file is
// written under a temporary name and renamed, so a reader never sees half a file.
#include <string>
#include <vector>

#include "libgeom/io/vtk_xml_file.hpp"
#include "libsolver/fluid/flow_solver.hpp"

namespace gisim::solver {

/// Writes the cell-centred fields of the solver's current state to `path` (.vti):
/// velocity [m/s] (face values averaged to cells), pressure [Pa], density [kg/m^3],
/// viscosity [Pa s], level_set [m], vorticity_magnitude [1/s].
void write_fields_vti(const std::string& path, const FlowSolver& solver, geom::VtkCompression compression);

/// Writes the zero contour of the cell-centred level set phi [m] (flying edges) to
/// `path` (.vtp). Returns the number of triangles.
long write_zero_level_set_vtp(const std::string& path, const Grid& grid, const Field& phi,
                              geom::VtkCompression compression);

/// Which cell field a PNG slice shows.
enum class SliceField { Density, Speed, Pressure, LevelSet };

/// Writes a PNG of one cell field on the cell layer normal to `axis` (0, 1, 2)
/// through `position` [m] (image axes x-z, y-z or x-y, up is the larger index),
/// colour-mapped blue (minimum) - white - red (maximum) over the slice's own range,
/// square blocks of pixels per cell (>= ~512 pixels across).
void write_slice_png(const std::string& path, const FlowSolver& solver, int axis, double position, SliceField field);

/// A ParaView time-series index: one entry per (time [s], file relative to the .pvd).
struct PvdEntry {
  double time;
  std::string file;
};
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

/// One collection of several series (e.g. fluid fields and structure) under one time index:
/// series k is written as part k, so ParaView opens them together as one multiblock dataset.
void write_pvd_parts(const std::string& path, const std::vector<const std::vector<PvdEntry>*>& series);

}  // namespace gisim::solver
