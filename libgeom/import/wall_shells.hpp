#pragma once
// The stomach wall grown outward from a cavity surface: the circular-muscle (CM) layer between
// the cavity and the CM/LM interface, the longitudinal-muscle (LM) layer between the interface
// and the outer surface, each an offset of the cavity along its smoothed vertex normals, so the
// three surfaces share one connectivity and the layers' end rings can be stitched between them.
// All lengths in metres.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "libgeom/import/surface_repair.hpp"

namespace gisim::geom {

/// One open end of the wall: its loop, its plane and the plane's normal out of the cavity.
struct WallEnd {
  std::vector<int> loop;  // vertex indices, the same in cavity, interface and outer
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), outward_normal = Eigen::Vector3d::Zero();
};

struct WallShells {
  TriSurface cavity, interface, outer;  // same faces; outward (away from the cavity) oriented
  std::vector<WallEnd> ends;
  double cm_thickness = 0, lm_thickness = 0;  // [m]
};

/// Offsets `cavity` (outward oriented, ends flat as clip_cavity_end leaves them) by cm_thickness
/// to the interface and by cm_thickness + lm_thickness to the outer surface. Each vertex moves
/// along its angle-weighted normal, smoothed `normal_smoothing` times over its neighbours so a
/// segmentation's facet noise does not roughen the shells, and lengthened by 1 / (mean cosine
/// to its faces' normals) so the normal distance to the cavity's faces is the thickness where
/// the surface bends; near an end the normals turn into the end's plane (fully at the end loop,
/// blending back to the surface's own over four wall thicknesses inward), so every shell ends
/// in the same plane. Throws std::runtime_error naming `source` when an end is not flat
/// (a loop vertex farther than 1e-6 of the loop's size from its best-fit plane) or a shell
/// folds over (an offset face whose normal turns by more than 90 degrees from its cavity face).
WallShells grow_wall_shells(const CavitySurface& cavity, double cm_thickness, double lm_thickness,
                            const std::string& source, int normal_smoothing = 3);

/// The quadrilateral strip between two loops of equal length in one plane (ring i of `inner`
/// to ring i of `outer`), each quad split by the diagonal through its lowest-numbered node (as
/// the layer's prisms are), triangle normals along `normal`: a layer's end face.
/// Vertex indices refer to inner_offset + loop[i] and outer_offset + loop[i].
Triangles end_ring(const std::vector<int>& loop, int inner_offset, int outer_offset, const Points3& nodes,
                   const Eigen::Vector3d& normal);

/// A triangulation of the planar disc a loop bounds (concentric copies of the loop shrunk toward
/// its centroid every `edge_length`, joined by strips, a fan at the centre), normals along
/// `normal`. Returns the disc's interior vertices (appended after `nodes`' rows, in order) and
/// triangles indexing nodes rows followed by the new vertices. The loop must be star-shaped
/// about its centroid (a section of a tube is).
struct Disc {
  Points3 interior;
  Triangles faces;
};
Disc end_disc(const std::vector<int>& loop, const Points3& nodes, const Eigen::Vector3d& normal, double edge_length);

}  // namespace gisim::geom
