#pragma once
// Static equilibrium of the discrete structure without fluid: find free nodal positions x with
//   R(x) = f_elastic(x) + f_pressure(x) = 0,
// f_elastic = -dE/dx (ElasticModel) and f_pressure the follower load of a pressure p [Pa] on a
// set of boundary triangles (traction -p n da on the deformed surface, n pointing out of the
// solid). Dirichlet components keep their values in x. Newton's method with the exact tangent
// (the Hessian of E plus the pressure load stiffness, which is not symmetric), sparse LU, and a
// backtracking line search on |R| that also rejects steps inverting an element; load stepping
// scales p and the activation (1 - lambda_e) together from 0 to 1. Used for the tube-dilation
// reference and for prestressed reference states.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <string>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"
#include "libsolver/structure/elastic_model.hpp"

namespace gisim::solver {

struct PressureLoad {
  double pressure = 0;                        ///< p [Pa]; positive pushes into the solid
  std::vector<std::array<int, 3>> triangles;  ///< node triples, oriented out of the solid
};

/// Triangles of `tris` oriented so their right-hand normal points out of the solid: each must
/// be a face of exactly one tet of `tets` (a boundary face); throws std::invalid_argument naming
/// the first triangle that is not.
std::vector<std::array<int, 3>> oriented_boundary_triangles(const geom::Points3& nodes, const geom::Tets& tets,
                                                            const geom::Triangles& tris);

/// Pressure p [Pa] on the mesh's named surface (mesh.tris with that surface name), oriented out
/// of the solid. Throws std::invalid_argument if the mesh has no such surface or it is empty.
PressureLoad pressure_on_surface(const geom::TetMesh& mesh, const std::string& surface, double pressure);

/// Nodal pressure forces [N] (N x 3, added to f): -p A_t / 3 on each node of triangle t,
/// A_t its deformed area vector.
void add_pressure_forces(const geom::Points3& x, const PressureLoad& load, geom::Points3& f);

/// Appends -d(pressure forces)/dx at x as triplets (3 node + component), 27 per triangle per
/// node pair: the load stiffness of the follower pressure (not symmetric).
void append_pressure_stiffness(const geom::Points3& x, const PressureLoad& load,
                               std::vector<Eigen::Triplet<double>>& triplets);

struct StaticOptions {
  int load_steps = 1;                ///< equal increments of p and of (1 - lambda)
  int max_newton_iterations = 30;    ///< per load step
  double residual_tolerance = 1e-9;  ///< |R| <= tol * |f_elastic at the first iterate of the step| (or of the load)
  int max_line_search = 30;          ///< step halvings
};

struct StaticReport {
  bool converged = false;
  int newton_iterations = 0;  ///< total over load steps
  double residual = 0;        ///< final |R| over free components [N]
  double energy = 0;          ///< final elastic energy [J]
};

/// Solves for x (N x 3 [m]: on entry the initial guess and the Dirichlet values). fixed: 3 N
/// flags (3 node + component) of Dirichlet components. The model's fiber rest lengths are the
/// target of the last load step and are restored on return. Throws std::invalid_argument on
/// size mismatch; returns converged = false (x at the last accepted iterate) when Newton stalls.
StaticReport solve_static(ElasticModel& model, const std::vector<char>& fixed, const PressureLoad* load,
                          geom::Points3& x, const StaticOptions& options = {});

}  // namespace gisim::solver
