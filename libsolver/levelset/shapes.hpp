#pragma once
// Initial phase shapes as signed distance functions. Negative inside the "inside"
// fluid, positive in the ambient ("outside") fluid; all lengths in metres.
#include <Eigen/Core>
#include <vector>

#include "libsolver/grid/grid.hpp"

namespace gisim::solver {

struct Shape {
  enum class Type { HalfSpace, Sphere, Box, Capsule, Union, Difference };
  Type type = Type::Sphere;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< half-space point / sphere centre / box lower / capsule end a
  Eigen::Vector3d point2 = Eigen::Vector3d::Zero();  ///< box upper / capsule end b
  Eigen::Vector3d normal =
      Eigen::Vector3d::UnitZ();  ///< half-space outward unit normal (points into the outside fluid)
  double radius = 0;             ///< sphere / capsule radius [m]
  double amplitude = 0;          ///< half-space perturbation amplitude [m]
  Eigen::Vector3d wavenumber = Eigen::Vector3d::Zero();  ///< perturbation wave vector [1/m]
  std::vector<Shape> children;                           ///< union: any number; difference: first minus the rest
};

/// Signed distance [m] of point x [m] to the shape (exact for sphere, box, capsule
/// (paper eqs. 9-10) and the unperturbed half-space; the perturbed half-space
/// n.(x - p) - A cos(k.x) is a level set with |grad| ~ 1 that reinitialisation fixes).
double signed_distance(const Shape& shape, const Eigen::Vector3d& x);

/// Samples the shape at every cell centre (ghosts included) into phi [m].
void sample_level_set(const Grid& grid, const Shape& shape, Field& phi);

}  // namespace gisim::solver
