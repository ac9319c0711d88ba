#pragma once
// The whole fiber-assign job on one mesh: check the inputs against each other, give every layer
// its fibers by the method its rule names, find the activation band of every element, and
// measure the result.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "libfiber/activation/activation_planes.hpp"
#include "libfiber/io/fiber_params.hpp"
#include "libfiber/io/guide_curves_file.hpp"
#include "libgeom/io/planes_file.hpp"
#include "libfiber/longitudinal/guide_curves.hpp"
#include "libfiber/quality/fiber_quality.hpp"
#include "libgeom/mesh/tet_mesh.hpp"

namespace gisim::fiber {

struct FiberInputs {
  const geom::TetMesh* mesh = nullptr;
  const geom::PlanesFile* planes = nullptr;
  const FiberParams* params = nullptr;
  const GuideCurvesFile* guide_curves = nullptr;  // may be null when no layer uses guide curves
  // File names, used only in error messages.
  std::string mesh_path, planes_path, params_path;
};

struct FiberField {
  geom::Points3 fiber;         // M x 3 unit; zero rows for matrix-only elements
  Eigen::VectorXi fiber_kind;  // M: 0 none, 1 circular, 2 longitudinal
  ActivationBands activation;  // plane (M, 0 none), distance (M) [m], per-plane counts
  Eigen::VectorXd arc_length;  // M: centerline arc length of the centroid's projection [m]
  geom::Points3 centroids;     // M x 3 [m]
  std::vector<GuideCurve> guide_curves;
  std::vector<LayerQuality> quality;      // one per mesh region
  double max_guide_curve_distance = 0.0;  // [m], LM centroids to their nearest curve
  GuideCurveLimits guide_curve_limits;    // the limits the guide curves were held to [m]
};

/// Progress messages for a human (one line each, no newline).
using ProgressFn = std::function<void(const std::string&)>;

/// Runs the job. Throws std::runtime_error with a one-line message naming the file and field at
/// fault when: a mesh region has no rule in the parameter file; a layer the planes-file model
/// requires is missing; a surface a rule needs is missing; an esophagus rule meets a planes file
/// without an esophagus block; guide curves are missing, miss the surface or leave an LM element
/// farther than the element-distance limit (guide_curve_limits) from every curve; activation bands overlap;
/// or a plane owns no element.
FiberField assign_fibers(const FiberInputs& inputs, const ProgressFn& progress);

}  // namespace gisim::fiber
