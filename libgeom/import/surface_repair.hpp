#pragma once
// A cavity surface from a segmentation (STL, OBJ, PLY through read_surface), made fit for
// meshing: validated as untrusted input, repaired where that is safe (CGAL), refused otherwise
// with one line naming the file and the problem, then clipped flat at its ends and remeshed to
// a uniform edge length. All lengths in metres.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "libgeom/io/surface_io.hpp"

namespace gisim::geom {

struct SurfaceRepairOptions {
  /// Openings whose diameter (largest distance between two of their boundary vertices) is
  /// below this are holes and are filled; wider ones are the tube's ends [m].
  double max_hole_diameter = 0.01;
  /// Faces whose area is below this fraction of the mean face area count as degenerate.
  double degenerate_area_fraction = 1e-10;
};

/// What repair_cavity_surface found and did, for the report and the log.
struct SurfaceRepairLog {
  long input_vertices = 0, input_faces = 0;
  long merged_vertices = 0;           // vertices closer than 1e-9 of the bounding diagonal to another, welded
  long removed_degenerate_faces = 0;  // zero-area or repeated-vertex faces removed
  long removed_duplicate_faces = 0;   // faces on the same three vertices as another, removed
  long removed_components = 0;        // connected components other than the largest (by area), removed
  long flipped_faces = 0;             // faces reoriented to agree with their neighbours and point outward
  long filled_holes = 0;              // openings narrower than max_hole_diameter, filled
  long filled_hole_faces = 0;         // faces those fills added
  long ends = 0;                      // openings kept as the tube's ends (0, 1 or 2)
};

/// A repaired cavity surface: one connected, oriented 2-manifold without self-intersections,
/// normals pointing out of the cavity, open only at its ends.
struct CavitySurface {
  TriSurface surface;
  /// The boundary loops kept as ends (at most 2), each as vertex indices into surface in order
  /// along the loop (first vertex not repeated at the end), in the direction that gives the
  /// fan (loop[i], loop[i+1], centroid) closing it the surface's outward orientation.
  std::vector<std::vector<int>> ends;
  SurfaceRepairLog log;
};

/// Repairs a surface read from `source`: validate_surface; weld near-duplicate vertices; remove
/// degenerate and duplicate faces and all but the largest connected component; make the
/// orientation consistent (a surface that cannot be oriented, i.e. non-manifold after the
/// above or a Moebius-like patch, is refused); fill openings narrower than max_hole_diameter
/// (CGAL triangulate_refine_and_fair_hole); refuse more than two wider openings; orient
/// outward (the signed volume with each end closed by a fan about its centroid is positive);
/// refuse self-intersections, naming how many face pairs intersect and where the first is.
/// Throws std::runtime_error "SOURCE: problem (what is allowed)".
CavitySurface repair_cavity_surface(const TriSurface& raw, const std::string& source,
                                    const SurfaceRepairOptions& options = {});

/// Cuts `cavity` by the plane through `origin` with unit `normal` where the plane crosses it
/// nearest `origin`, and removes what lies beyond that crossing ((p - origin) . normal > 0,
/// reached from it without crossing the plane), so that the cut leaves a flat end loop, which
/// becomes one of the result's ends; other crossings of the plane (a bent tube's far side) are
/// left whole. An existing end beyond the cut is removed with it, and the cut takes its place
/// in `ends` (else it is appended). Vertices
/// within 1e-3 of the mean edge length of the plane are first moved onto it, so that the cut
/// leaves no needle triangles; the end loop's vertices lie on the plane to rounding.
/// Throws std::runtime_error naming `source` when the plane does not cut the surface in exactly
/// one closed loop where it cuts (it misses, removes everything, crosses an existing end or
/// would leave a third opening).
CavitySurface clip_cavity_end(const CavitySurface& cavity, const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
                              const std::string& source);

/// Isotropic remeshing (CGAL) to edge length about `edge_length` [m]. The ends' loops are
/// remeshed along with the surface but only along themselves: their edges are split at
/// midpoints and collapsed onto an endpoint, never flipped, and their vertices slide along the
/// loop only, so every end vertex stays on its old loop's polyline and a flat end stays flat
/// in its plane. The result keeps the orientation and the ends (re-indexed, in their order).
/// Throws std::runtime_error when `edge_length` or `iterations` is not positive, or the
/// surface's boundary is not exactly its ends.
CavitySurface remesh_cavity_surface(const CavitySurface& cavity, double edge_length, int iterations = 3);

}  // namespace gisim::geom
