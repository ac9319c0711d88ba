#pragma once
// Interaction (quadrature) points of a linear-tet structure for spreading and interpolation.
//
// Element e is cut into n_e^3 sub-tets of equal volume (the Kuhn/Freudenthal lattice of the
// tet scaled by n_e: the reference tet {0 <= z <= y <= x <= 1} is one Kuhn simplex of the unit
// cube, and its n-scaled copy is tiled by Kuhn simplices of the n^3 unit cubes); one point at
// each sub-tet centroid with weight V_e / n_e^3 (V_e the reference volume). The rule is exact
// for linear functions, so sum_q w_q N_a(X_q) = V_e / 4 and spreading conserves total force.
// n_e = max(1, ceil(point_density * L_e / (2 h))), L_e the longest deformed edge, with
// point_density IBAMR's "points per grid cell" (default 2): the n_e^3 points of a tet of
// volume V ~ L^3 / (6 sqrt 2) are spaced on average (V / n^3)^(1/3) = 0.49 L_e / n_e <= h /
// point_density, i.e. neighbouring points about h/2 apart by default. Orders are chosen anew
// at each update() from the deformed positions, as IBAMR does.
#include <Eigen/Core>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::solver {

/// Largest subdivision per element edge (n^3 points per element); beyond it update() throws.
constexpr int kMaxSubdivision = 24;

class InteractionPoints {
 public:
  /// tets: M x 4 over N nodes; reference_volumes: M entries [m^3].
  InteractionPoints(const geom::Tets& tets, Eigen::Index node_count, const Eigen::VectorXd& reference_volumes);

  /// Chooses every element's order from current positions x (N x 3) [m] and grid spacing h [m]
  /// and places the points. Throws std::runtime_error if an element needs more than
  /// kMaxSubdivision (an element much larger than h, or a blown-up structure).
  void update(const geom::Points3& x, double h, double point_density = 2.0);

  Eigen::Index count() const { return positions_.rows(); }
  /// Point positions (P x 3) [m] and weights (P) [m^3, reference volume].
  const geom::Points3& positions() const { return positions_; }
  const Eigen::VectorXd& weights() const { return weights_; }
  /// Subdivision n_e of element e and the first point index of each element (M + 1 entries).
  int subdivision(Eigen::Index e) const { return order_[static_cast<std::size_t>(e)]; }
  const std::vector<Eigen::Index>& element_offsets() const { return offset_; }

  /// Point values of a nodal P1 field: v_q = sum_a N_a(X_q) nodal_a (nodal N x 3 -> P x 3).
  void values_from_nodal(const geom::Points3& nodal, geom::Points3& at_points) const;
  /// Weighted transpose: b_a = sum_q w_q N_a(X_q) v_q (P x 3 -> N x 3), the right-hand side
  /// of the L2 projection of point values onto the nodal space. Deterministic (per-node sums).
  void weighted_nodal_sums(const geom::Points3& at_points, geom::Points3& nodal);
  /// Point forces w_q v_q (P x 3) [N] from a nodal force density [N/m^3]: the input of spreading.
  void point_forces_from_density(const geom::Points3& nodal_density, geom::Points3& forces) const;

  /// Barycentric coordinates (n^3 x 4) of the points of one element of order n.
  static Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> lattice(int n);

 private:
  const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& table(int n) const {
    return tables_[static_cast<std::size_t>(n)];
  }

  geom::Tets tets_;
  Eigen::VectorXd volume_;
  Eigen::Index node_count_;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>> tables_;  ///< by order
  std::vector<int> order_;
  std::vector<Eigen::Index> offset_;
  geom::Points3 positions_;
  Eigen::VectorXd weights_;
  std::vector<int> node_entry_offset_, node_entry_;  ///< node -> 4 e + local
  std::vector<double> element_sum_;                  ///< M x 12 scratch
};

}  // namespace gisim::solver
