#pragma once
// The fiber-quality figures written to the report every run and checked by the tests.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "libfiber/activation/activation_planes.hpp"
#include "libfiber/geometry/tet_geometry.hpp"
#include "libfiber/io/fiber_params.hpp"

namespace gisim::fiber {

/// Mean, 95th percentile and maximum of a set of angles [deg]; count 0 when the set was empty.
struct AngleStats {
  long count = 0;
  double mean = 0.0, p95 = 0.0, max = 0.0;
};

/// Statistics of `angles` [deg] (reorders a copy).
AngleStats angle_stats(std::vector<double> angles);

struct LayerQuality {
  std::string name;
  FiberKind kind = FiberKind::none;
  long elements = 0;
  long with_fiber = 0;          // elements with |f| > 0.5
  double unit_error_max = 0.0;  // max | |f| - 1 | over with_fiber elements
  /// circular: |90 - angle(f, axis)|; longitudinal: angle(f, axis) with |cos| (f ~ -f). The axis
  /// is the centerline tangent at the element's arc length (the esophagus axis for esophagus
  /// layers).
  AngleStats axis_deviation;
  /// longitudinal with wall faces: angle(f, axis projected into the wall's tangent plane), with
  /// |cos|; separates a fiber that follows a tapering or curving wall (large axis_deviation,
  /// small here) from one that turns away from the centerline direction.
  AngleStats axis_in_wall_angle;
  /// layers with wall faces: |90 - angle(f, n)| for the flat normal n of the nearest face (how far
  /// the fiber leaves the wall's tangent plane; the faceting of the wall bounds it from below).
  AngleStats wall_normal_deviation;
  /// angle between the fibers of face-neighbouring elements of the layer, with |cos|.
  AngleStats neighbour_angle;
  long fallbacks = 0;  // elements that needed a method's degenerate-case rule
};

/// Per-layer figures. Inputs: region names/ids (mesh), kinds per region (`layer_kinds`), fibers
/// M x 3, axes M x 3 (unit reference axis per element), wall_normals M x 3 (unit flat normal of
/// the nearest wall face; zero rows for elements of layers without wall faces), neighbours M x 4.
std::vector<LayerQuality> layer_quality(const geom::TetMesh& mesh, const std::vector<FiberKind>& layer_kinds,
                                        const geom::Points3& fibers, const geom::Points3& axes,
                                        const geom::Points3& wall_normals, const FaceNeighbours& neighbours);

}  // namespace gisim::fiber
