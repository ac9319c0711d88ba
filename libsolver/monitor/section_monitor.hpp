#pragma once
// Lumen cross-sections of the deformed cavity at fixed planes (the stomach's section planes of
// stomach-geom's planes.json, read by geom::read_planes_file): the lumen area in each plane and the fluid's axial
// velocity through it (along the plane normal, which points from the fundus toward the pylorus, the direction the
// peristaltic wave travels; negative is retrograde).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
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
  /// (N x 3 [m]); h: grid spacing [m] (velocity samples h/2 apart).
  /// The lumen of a plane is one closed loop of the wall's cut, its segments joined through the
  /// mesh edges they end on: the innermost closed loop round the plane origin, or, once the
  /// lumen has moved off the origin, the largest closed loop whose centroid lies within
  /// reach * max(semi_major, semi_minor) of it. Only loops with a point within that radius
  /// count, so a plane does not pick up distant parts of the J-shaped stomach it also crosses;
  /// open chains (where the plane meets the wall's open rim) never count, since their shoelace
  /// sum depends on the origin. Planes without a lumen loop in the reference state (e.g. one
  /// lying exactly on an open end) are left out: planes() lists the ones measured.
  SectionMonitor(std::vector<geom::SectionPlane> planes, std::vector<std::array<int, 3>> wall,
                 const geom::Points3& reference, double h, double reach = 1.3);

  const std::vector<geom::SectionPlane>& planes() const { return planes_; }

  /// One measure per plane at positions x (N x 3 [m]) with face velocity u (interpolated with
  /// `interaction`'s kernel): area enclosed by the lumen loop, velocity sampled inside it only.
  /// A plane whose cut no longer has a lumen loop gets area 0 and velocity 0.
  void measure(const geom::Points3& x, const FaceField& u, const MacInteraction& interaction,
               std::vector<SectionMeasure>& out);

 private:
  /// A cut segment in plane coordinates, from (s0, t0) on mesh edge `from` to (s1, t1) on edge
  /// `to` (edges keyed by their sorted node pair, so neighbouring triangles join exactly).
  struct Segment {
    double s0, t0, s1, t1;
    std::uint64_t from, to;
  };
  /// A closed loop: order_[begin, end) are its segments, head to tail.
  struct Loop {
    std::size_t begin, end;
  };

  /// Fills segments_ with the wall's cut by plane pl at positions x.
  void cut(const geom::Points3& x, const geom::SectionPlane& pl);
  /// Chains segments_ into loops_ (closed ones only) through their shared edges.
  void assemble_loops();
  /// Cuts, assembles and returns the index in loops_ of pl's lumen loop, or -1 if it has none.
  int lumen(const geom::Points3& x, const geom::SectionPlane& pl);

  std::vector<geom::SectionPlane> planes_;
  std::vector<std::array<int, 3>> wall_;
  double spacing_, reach_;
  // Scratch, reused every call.
  std::vector<Segment> segments_;
  std::vector<std::pair<std::uint64_t, int>> starts_;  ///< (from edge, segment), sorted
  std::vector<int> next_;                              ///< segment that follows each one, -1 if none
  std::vector<char> visited_;
  std::vector<int> order_;
  std::vector<Loop> loops_;
  std::vector<double> crossings_;
  geom::Points3 samples_, sample_u_;
};

}  // namespace gisim::solver
