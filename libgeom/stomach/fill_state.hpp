#pragma once
// Fill states: the default anatomy mapped to another cavity volume the way a stomach fills.
// Receptive relaxation and accommodation widen the fundus and body most, the antrum keeps its
// tone and widens less, and the pyloric sphincter and the duodenum keep their size; the stomach
// also lengthens as it fills. One lateral factor lambda, found for the requested volume, drives
// all of it through each section's distensibility d in [0, 1]:
//   semi-axes of section k          x (1 + (lambda - 1) d_k)
//   centerline between planes k, k+1 x (1 + (alpha - 1) (d_k + d_k+1) / 2), alpha = lambda^exponent
//   fundus dome depth               x (1 + (alpha - 1) d_1)
// The centerline's shape is scaled about its first point to the new length, and the planes are
// placed at their new arc lengths, so segments of non-distensible sections keep their length in
// metres (the pyloric canal to the duodenum). With fill_wall "conserve_volume", each section's CM
// and LM thin by 1 + (w - 1) d_k, with w chosen so that the wall volume is conserved.

#include <string>

#include "libgeom/stomach/geometry_params.hpp"

namespace gisim::geom {

struct FilledStomach {
  StomachParams params;  ///< the mapped stomach (fill_volume and the other fill keys kept as given)
  FillState state;
};

/// Applies the fill state of `given` (its fill_volume, fill_wall, fill_axial_exponent and the sections'
/// distensibility).
///
/// Inputs:
///   given   validated stomach parameters as read (lengths [m], fill_volume [m^3]; 0: no fill)
///   source  the parameter file, for messages
/// Output: the mapped parameters, whose design cavity volume (design_cavity_volume) equals given.fill_volume to a
///   relative 1e-9, and what was done (factors, volumes [m^3]). With fill_volume 0, `given` itself and the state of
///   no fill (factors 1, volumes 0).
/// Throws core::InputError "SOURCE: field 'stomach.fill_volume' = V: ..." naming the reachable range [m^3] when no
///   lateral factor reaches V: below the range a section between plane 2 and the pylorus would become narrower than
///   the pylorus (or than 1 mm), above it the sections would overlap on the centerline's inner bend (or exceed
///   0.2 m). With "conserve_volume", an error names stomach.fill_wall when the conserving thickness leaves
///   [0.1, 20] mm.
FilledStomach fill_stomach(const StomachParams& given, const std::string& source);

}  // namespace gisim::geom
