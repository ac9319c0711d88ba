#pragma once
// Fibers of the esophagus layers about its straight axis: circular fibers in the planes normal
// to the axis (tangent to the circles about it), longitudinal fibers along it.

#include <Eigen/Core>
#include <vector>

#include "libfiber/io/fiber_params.hpp"
#include "libgeom/io/planes_file.hpp"

namespace gisim::fiber {

/// Assigns esophagus fibers of `kind` (circular or longitudinal) to the listed elements.
/// Inputs: centroids M x 3 [m], elements (rows), axis (planes file "esophagus" block).
/// Output: rows `elements` of fibers (M x 3) set to unit vectors.
/// Returns the number of elements on the axis itself, whose circular direction is undefined
/// (they get an arbitrary unit vector normal to the axis).
long assign_esophagus_fibers(const geom::Points3& centroids, const std::vector<int>& elements,
                             const geom::EsophagusAxis& axis, FiberKind kind, geom::Points3& fibers);

}  // namespace gisim::fiber
