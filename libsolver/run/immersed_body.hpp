#pragma once
// An immersed body of a run: anything that moves with the fluid and pushes on it. The run
// holds a list of them; one step is
//   1. every body computes its force at the step midpoint and spreads it (each body is a
//      ForceSource of the fluid, registered while it lives),
//   2. the fluid steps once with the sum of all its force sources,
//   3. every body interpolates the average fluid velocity (u^n + u^{n+1})/2 and moves.
// A body also declares its diagnostics columns and extra per-step tables, writes its output
// frames and its checkpoint, so the run loop never knows what kind of body it holds.
// ImmersedStructure (the IBFE fiber structure) is the first kind.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "libgeom/mesh/tet_mesh.hpp"
#include "libsolver/coupling/ibfe_coupling.hpp"
#include "libsolver/io/csv_table.hpp"
#include "libsolver/structure/boundary_faces.hpp"

namespace gisim::solver {

/// What a body's move reports to the run (progress, the interaction-point total).
struct BodyStepReport {
  Eigen::Index interaction_points = 0;  ///< of this step's spread
  double min_J = 1;                     ///< smallest det F at the new state (1 for a rigid body)
};

/// A per-step CSV file a body writes besides diagnostics.csv (the structure's sections.csv).
struct BodyTable {
  std::string file;  ///< file name in the output directory
  std::vector<CsvColumn> columns;
  std::function<void()> prepare;  ///< before each row (a measurement the getters share)
};

class ImmersedBody {
 public:
  virtual ~ImmersedBody() = default;

  /// Names its frame series (<name>_NNNNNN.vtu, <name>.pvd) and checkpoint
  /// (<stem>_<name><ext>); unique within a run.
  virtual const std::string& name() const = 0;

  /// Largest explicit step [s] the body allows.
  virtual double stable_dt() const = 0;
  /// Step part 1 for a step of dt from the fluid's current time: midpoint force, spread.
  virtual void spread_midpoint_force(double dt) = 0;
  /// Step part 3 after the fluid stepped: move with the average fluid velocity [m/s]. Throws
  /// std::runtime_error when the body breaks (inverted elements).
  virtual BodyStepReport move(double dt, const FaceField& average_fluid_velocity) = 0;
  /// Interaction points of the last spread (the body's share of the coupling cost).
  virtual Eigen::Index interaction_points() const = 0;
  /// Seconds in force evaluation and coupling (its mass solves included) since construction;
  /// its `fluid` entry is the run's to fill.
  virtual IBFETimes times() const = 0;
  virtual Eigen::Index node_count() const = 0;
  virtual Eigen::Index element_count() const = 0;

  /// Checkpoint of the body's state: with the fluid's it restarts a run bit for bit.
  virtual void write_checkpoint(const std::string& path) const = 0;
  virtual void read_checkpoint(const std::string& path) = 0;

  /// The body's columns of diagnostics.csv (appended after the fluid's) and its extra tables.
  virtual std::vector<CsvColumn> diagnostics_columns() = 0;
  virtual std::vector<BodyTable> tables() = 0;

  /// Output frame (.vtu) at the current state.
  virtual void write_frame(const std::string& path, geom::VtkCompression compression) = 0;
  /// Current positions [m] and boundary faces, for mid-plane frames.
  virtual const geom::Points3& positions() const = 0;
  virtual const std::vector<StructureFace>& boundary() const = 0;
};

}  // namespace gisim::solver
