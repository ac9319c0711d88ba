#pragma once
// Measuring the built model: the Table 1 figures and the per-plane section sizes and wall
// thicknesses, taken from the tetrahedral mesh itself (its named surfaces), not from the
// construction curves, so they check what the solver will actually get.

#include <array>
#include <string>
#include <vector>

#include "libgeom/io/planes_file.hpp"
#include "libgeom/io/surface_io.hpp"
#include "libgeom/mesh/tet_mesh.hpp"
#include "libgeom/stomach/stomach_layout.hpp"

namespace gisim::geom {

/// An end plane of the fluid space: a point on it and its unit normal pointing out of the fluid.
struct CapPlane {
  Eigen::Vector3d origin, outward_normal;
};

/// The fluid space's closed boundary: the mesh faces of the named wall surfaces (oriented away
/// from the fluid, i.e. into the wall tets they bound) plus the faces of the named end caps,
/// each oriented along the outward normal of the cap plane nearest to it.
TriSurface fluid_boundary(const TetMesh& mesh, const std::vector<std::string>& wall_surfaces,
                          const std::vector<std::string>& cap_surfaces, const std::vector<CapPlane>& cap_planes);

/// Segments (pairs of points [m]) where the plane through `origin` with unit `normal` cuts the
/// triangles of the named surface: a section view of the mesh.
std::vector<std::array<Eigen::Vector3d, 2>> cut_surface(const TetMesh& mesh, const std::string& surface,
                                                        const Eigen::Vector3d& origin, const Eigen::Vector3d& normal);

/// Closed boundary of the union of the tets of one region, oriented outward.
TriSurface region_boundary(const TetMesh& mesh, int region);

struct PlaneMeasure {
  int index = 0;
  double major_diameter = 0, minor_diameter = 0;  // cavity extents in the plane [m]
  double cm_mean = 0, cm_min = 0, cm_max = 0;     // distance cavity wall -> CM/LM interface [m]
  double lm_mean = 0, lm_min = 0, lm_max = 0;     // distance interface -> outer surface [m]
  long samples = 0;
};

struct MeshMeasurements {
  Table1Figures table1;  // all figures measured on the mesh
  std::vector<PlaneMeasure> planes;
};

/// Section diameters (cavity cut by each plane, extents along its axes), wall thicknesses
/// (point-to-surface distances from the cut points, on planes first_thickness_plane ..
/// last_thickness_plane) and the cavity volume (enclosed by fluid_boundary with `cap_planes`) of
/// a stomach mesh (surfaces cavity, CM_LM_interface, outer, cavity_end); the widest diameter over
/// planes up to `pylorus_plane`, the pyloric diameter at it. Curvatures and centerline are left 0.
MeshMeasurements measure_sections(const TetMesh& mesh, const std::vector<SectionPlane>& planes, int pylorus_plane,
                                  const std::vector<CapPlane>& cap_planes, int first_thickness_plane,
                                  int last_thickness_plane);

/// Measures a stomach mesh (regions CM, LM; surfaces cavity, CM_LM_interface, outer,
/// cavity_end): curvature lengths from the cavity wall cut by the symmetry plane y = 0, section
/// diameters from the cavity wall cut by each plane, thicknesses as point-to-surface distances
/// from the cut points, cavity volume enclosed by fluid_boundary. `junction_angle` places the
/// cardia on the dome (EsophagusParams::junction_angle). Thickness samples are taken on planes
/// in [first_thickness_plane, last_thickness_plane] (away from the dome and the pylorus).
MeshMeasurements measure_stomach_mesh(const TetMesh& mesh, const StomachLayout& layout, double junction_angle,
                                      int first_thickness_plane, int last_thickness_plane);

}  // namespace gisim::geom

namespace gisim::geom {

/// The plane a centerline bends in (least squares through its points): a curved stomach's
/// "symmetry plane" when it has none, as an imported one does not.
struct BendPlane {
  Eigen::Vector3d origin, normal;  // a point (the centerline's mean) and the unit normal
  Eigen::Vector3d along, across;   // in-plane unit axes: fundus to pylorus, and normal x along
  double max_offset = 0;           // farthest centerline point from the plane [m]
};
BendPlane centerline_bend_plane(const Centerline& centerline);

/// The curvatures of Table 1 on any mesh with a "cavity" surface (tets not needed) and the
/// centerline's length to the pylorus plane, into `t`: the two sides of the cavity cut by the
/// centerline's bend plane between plane 1 and the pylorus plane, the longer being the greater.
void measure_bend_curvatures(const TetMesh& mesh, const PlanesFile& planes, int pylorus_plane, Table1Figures& t);

/// Table 1 of an imported stomach mesh: measure_sections on the planes file's planes, the
/// centerline from its start to the pylorus plane, and the curvatures as the two sides of the
/// cavity cut by the centerline's bend plane between plane 1 and the pylorus plane (the longer
/// is the greater curvature; with no cardia to start from, both begin at plane 1).
MeshMeasurements measure_imported_mesh(const TetMesh& mesh, const PlanesFile& planes, int pylorus_plane,
                                       const std::vector<CapPlane>& cap_planes, int first_thickness_plane,
                                       int last_thickness_plane);

}  // namespace gisim::geom
