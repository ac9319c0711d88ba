#pragma once
// Lumen cross-sections of the deformed cavity at fixed planes (the stomach's section planes of
// stomach-geom's planes.json, read by geom::read_planes_file): the lumen area in each plane and the fluid's axial
// velocity through it (along the plane normal, which points from the fundus toward the pylorus, the direction the
// peristaltic wave travels; negative is retrograde).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "libsolver/coupling/mac_interaction.hpp"
#include "libsolver/grid/grid.hpp"
#include "libgeom/io/planes_file.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

struct SectionMeasure {
  double area = 0;        ///< lumen area [m^2]
  double axial_mean = 0;  ///< mean u.n over the lumen [m/s]
  double axial_min = 0;   ///< [m/s]
  double axial_max = 0;   ///< [m/s]
};

class SectionMonitor {
 public:
  /// wall: inner wall triangles (node ids, normals into the cavity) at reference positions
  /// (N x 3 [m]); h: grid spacing [m] (velocity samples h/2 apart). Only wall pieces within
  /// reach * semi_major of a plane's origin count for that plane, so a plane does not pick up
  /// distant parts of the J-shaped stomach it also crosses. Planes that do not cut the wall in
  /// the reference state (e.g. one lying exactly on an open end) are left out: planes() lists
  /// the ones measured.
  SectionMonitor(std::vector<geom::SectionPlane> planes, std::vector<std::array<int, 3>> wall,
                 const geom::Points3& reference, double h, double reach = 1.3);

  const std::vector<geom::SectionPlane>& planes() const { return planes_; }

  /// One measure per plane at positions x (N x 3 [m]) with face velocity u (interpolated with
  /// `interaction`'s kernel). A plane that no longer meets the wall gets area 0 and velocity 0.
  void measure(const geom::Points3& x, const FaceField& u, const MacInteraction& interaction,
               std::vector<SectionMeasure>& out);

 private:
  /// Fills segments_ with the wall's cut by plane pl at positions x.
  void cut(const geom::Points3& x, const geom::SectionPlane& pl);

  std::vector<geom::SectionPlane> planes_;
  std::vector<std::array<int, 3>> wall_;
  double spacing_, reach_;
  // Scratch, reused every call.
  std::vector<std::array<double, 4>> segments_;  ///< in-plane (s0, t0, s1, t1)
  std::vector<double> crossings_;
  geom::Points3 samples_, sample_u_;
};

}  // namespace gisim::solver
