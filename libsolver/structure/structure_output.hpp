#pragma once
// ParaView output of the structure: one VTK XML unstructured grid (.vtu) per frame on the
// deformed positions, meant to sit next to the fluid's .vti files under the same .pvd time
// index (io/vtk_output.hpp write_pvd).
#include <Eigen/Core>
#include <string>

#include "libgeom/io/vtk_xml_file.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

struct StructureFrame {
  double time = 0;                                    ///< [s], written as the TimeValue field
  const geom::TetMesh* reference = nullptr;           ///< reference nodes [m], tets, tet_region
  const geom::Points3* positions = nullptr;           ///< N x 3 current positions [m]
  const geom::Points3* velocities = nullptr;          ///< N x 3 [m/s]
  const Eigen::VectorXd* lambda = nullptr;            ///< M fiber rest lengths
  const Eigen::VectorXd* J = nullptr;                 ///< M det F
  const Eigen::VectorXd* fiber_stretch = nullptr;     ///< M |F a| (0 without fiber)
  const Eigen::VectorXi* activation_plane = nullptr;  ///< M
};

/// Writes `path` (.vtu, binary appended): points at the current positions, point arrays
/// "displacement" [m] and "velocity" [m/s], cell arrays "layer", "activation_plane",
/// "lambda", "J", "fiber_stretch". Written under a temporary name and renamed. Throws
/// std::invalid_argument on missing or mis-sized arrays, std::runtime_error on I/O failure.
void write_structure_vtu(const std::string& path, const StructureFrame& frame, geom::VtkCompression compression);

}  // namespace gisim::solver
