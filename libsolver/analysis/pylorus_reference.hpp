#pragma once
// What the wall alone does at a section plane: the lumen area in the reference state and in the
// static equilibrium of the structure without fluid under the case's fiber rest lengths at a
// time t. The peristalsis report compares the pylorus lumen of the FSI run with it: what
// differs is what the fluid (its pressure and motion) does to the closure, or a coupling error.
//
// The free wall has rigid modes, so nodes farther than free_radius * max(semi_major,
// semi_minor) from the plane's origin are held at their reference positions; the solve runs on
// the elements that touch a free node (exactly the full problem with those nodes fixed, as the
// other elements only load fixed components). The area is measured by the run's own
// SectionMonitor (the inner wall of CavityMonitor cut by the plane) at the deformed positions.
// The default, 4 radii (32 mm at the stomach's pylorus, taking in planes 11 to 14): at t = 2 s
// of the window schedule the demo mesh's plane-12 area moves by 0.14% between 3 and 8 radii.
// With the literal schedule, whose antrum planes all contract at once, it moves by 0.5% per
// radius from 3 to 6, and from 8 radii on the free part takes in the contracting antrum, whose
// change of shape carries the wall across the fixed plane: the area is no longer the
// sphincter's.
#include "libsolver/case/case.hpp"
#include "libsolver/structure/static_solve.hpp"

namespace gisim::solver {

struct SectionReferenceOptions {
  /// Nodes within free_radius plane radii of the plane's origin move; the rest stay fixed.
  double free_radius = 4;
  /// Newton settings (one load step: the stomach's plane 12 converges in 5 iterations, and the
  /// sparse LU of each costs most of the time); a solve that does not converge is retried from
  /// the reference state with twice the load steps, up to max_load_steps.
  StaticOptions solver;
  int max_load_steps = 16;
};

struct SectionReference {
  double rest_area_m2 = 0, static_area_m2 = 0;
  bool converged = false;     ///< false: static_area_m2 is that of the last accepted Newton iterate
  int free_nodes = 0;         ///< nodes the solve moved
  int load_steps = 0;         ///< of the last attempt
  int newton_iterations = 0;  ///< of the last attempt
};

/// The lumen area of section plane `plane` (a planes.json index) in the reference state and
/// in the static equilibrium of the wall without fluid under the case's rest lengths at time t
/// [s]. Throws core::InputError "FILE: field ...: ..." when the case has no structure, no
/// sections or no cavity layers, when the planes file has no plane `plane` or the plane does not
/// cut the inner wall, and when a piece of the free wall touches no fixed node (free_radius too
/// large for the mesh: the solve would float).
SectionReference static_section_area(const Case& c, int plane, double t, const SectionReferenceOptions& options = {});

}  // namespace gisim::solver
