#pragma once
// Element quality of linear tetrahedra.

#include <string>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::geom {

/// Gamma quality 3 * inradius / circumradius of tet e: 1 for the regular tet, 0 when flat.
double tet_gamma(const TetMesh& mesh, long e);
/// Smallest of the six dihedral angles of tet e [rad] (regular tet: acos(1/3) = 70.53 deg).
double tet_min_dihedral(const TetMesh& mesh, long e);

struct RegionQuality {
  std::string region;
  long tets = 0;
  double volume = 0;                     // [m^3]
  double gamma_min = 0, gamma_mean = 0;  // gamma = 3 r_in / r_circ
  double min_dihedral = 0;               // [rad]
  long gamma_below_0_1 = 0;              // count of poor tets
  double edge_mean = 0;                  // mean edge length [m]
};

/// Per-region quality statistics (threaded over tets).
std::vector<RegionQuality> mesh_quality(const TetMesh& mesh);

}  // namespace gisim::geom
