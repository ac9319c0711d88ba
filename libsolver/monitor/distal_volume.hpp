#pragma once
// The volume of the cavity beyond each section plane (on the side its normal points to: toward
// the pylorus for the stomach's planes), on the deformed wall. With Q_i the fluid flux through
// plane i (positive along the normal) and Q_out the outflow through the caps beyond it,
//   d V_i / dt = Q_i - Q_out,
// a conservation identity that tests the section flux, the cavity's outflow and the wall's
// leak together.
//
// How: V_i = (1/3) * integral over the boundary of the region of (x - o_i).nu dA; the region is
// bounded by the wall and caps beyond the plane and by the plane's own section, where
// (x - o_i).nu = 0. So V_i is the signed-volume sum over the wall and cap triangles clipped to
// the plane's positive half-space, each taken relative to the plane origin o_i, over the part of
// the wall that belongs to this section: the triangles connected (across edges, at the
// reference positions) to the section's cut near o_i through triangles on the positive side,
// widened by two rings of neighbours so the wall may move against the fixed plane. A distant
// piece of the J-shaped stomach that also lies beyond the infinite plane is not counted.
#include <array>
#include <vector>

#include "libgeom/io/planes_file.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

class DistalVolumeMonitor {
 public:
  /// planes: the section planes (origin, unit normal, semi-axes [m]); wall: inner wall triangles
  /// (node ids, right-hand normal into the cavity); rims: the wall's open rims as node loops
  /// (CavityMonitor::rims(), capped by a fan from their centroid); reference: N x 3 [m]. reach:
  /// the section's cut counts within reach * max(semi-axes) of the origin (as SectionMonitor).
  /// A plane that does not cut the wall near its origin gets an empty region (volume 0).
  DistalVolumeMonitor(const std::vector<geom::SectionPlane>& planes, const std::vector<std::array<int, 3>>& wall,
                      const std::vector<std::vector<int>>& rims, const geom::Points3& reference, double reach = 1.3);

  /// Volume [m^3] beyond each plane at positions x (N x 3 [m]), one entry per plane (resized).
  void measure(const geom::Points3& x, std::vector<double>& volumes) const;

 private:
  struct Region {
    std::vector<int> wall_triangles;  ///< indices into wall_
    std::vector<int> caps;            ///< indices into rims_
  };
  std::vector<geom::SectionPlane> planes_;
  std::vector<std::array<int, 3>> wall_;
  std::vector<std::vector<int>> rims_;
  std::vector<Region> regions_;  ///< one per plane
};

}  // namespace gisim::solver
