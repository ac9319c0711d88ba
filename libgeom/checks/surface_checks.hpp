#pragma once
// Sanity checks of triangle surfaces (cavity, interfaces, outer wall) before they are meshed or
// handed to the solver: closed, free of self-intersections, outward oriented, enclosing a volume.

#include <string>
#include <vector>

#include "libgeom/io/surface_io.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::geom {

struct SurfaceReport {
  long vertices = 0;                 // rows of TriSurface::vertices
  long faces = 0;                    // rows of TriSurface::faces
  long boundary_edges = 0;           // edges used by exactly one face
  long non_manifold_edges = 0;       // edges used by three or more faces
  long inconsistent_edges = 0;       // edges used by two faces that traverse it in the same direction
  long non_manifold_vertices = 0;    // vertices whose faces form more than one fan (e.g. a bow tie)
  long self_intersecting_pairs = 0;  // face pairs that intersect other than in a shared vertex or
                                     // edge; -1 when not evaluated (not an oriented manifold)
  bool closed = false;               // an oriented 2-manifold without boundary
  bool self_intersects = false;      // self_intersecting_pairs > 0
  bool outward = false;              // closed and the normals point out of the enclosed volume
  bool bounds_volume = false;        // closed, free of self-intersections, and nested components
                                     // alternate orientation (CGAL's does_bound_a_volume); also true
                                     // for a surface inverted as a whole, which bounds the outside
  double enclosed_volume = 0.0;      // [m^3], signed: positive when outward oriented; NaN when not closed
  double area = 0.0;                 // [m^2]
};

/// Measures and checks a triangle surface (N vertices, K faces, coordinates in m).
/// Open, non-manifold or inconsistently oriented surfaces are reported, not rejected: the counts
/// are filled in and the checks that need a closed oriented manifold are left false.
/// Throws std::runtime_error only when the surface fails validate_surface.
SurfaceReport check_surface(const TriSurface& surface);

/// Throws std::runtime_error with one line "<name>: <first failed check>" unless `surface` is a
/// closed, oriented, manifold surface without self-intersections, outward oriented and bounding
/// a volume.
void require_closed_outward(const TriSurface& surface, const std::string& name);

/// Boundary of the union of the tets `tet_ids` (rows of `tets`, M x 4 positively oriented node
/// indices into `nodes`, N x 3 [m]): the tet faces used by exactly one of those tets, oriented
/// with normals pointing out of the tets. Vertices are the used nodes only, in order of first
/// use. Throws std::runtime_error on an out-of-range or repeated tet id or node index.
TriSurface boundary_surface(const Points3& nodes, const Tets& tets, const std::vector<int>& tet_ids);

}  // namespace gisim::geom
