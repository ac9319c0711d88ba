#pragma once
// The immersed structure of a run: the fiber mesh, its elastic model, the activation schedule,
// the IBFE coupling to the flow solver and the structure's diagnostics (cavity volume and
// outflow, lumen sections, energies, element health), outputs and checkpoint. The time loop
// (run/simulation.cpp) owns one when the case has a "structure" block.
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "libsolver/case/case.hpp"
#include "libsolver/coupling/ibfe_coupling.hpp"
#include "libsolver/monitor/cavity_monitor.hpp"
#include "libsolver/monitor/section_monitor.hpp"
#include "libsolver/structure/boundary_faces.hpp"
#include "libsolver/structure/diagnostics.hpp"
#include "libsolver/structure/structure_mesh.hpp"

namespace gisim::solver {

class ImmersedStructure {
 public:
  /// Reads settings.mesh (throws std::runtime_error naming the file and field on bad input)
  /// and couples it to `fluid` (which must outlive this object). Fiber rest lengths start at
  /// the schedule's values at t = fluid time.
  ImmersedStructure(const StructureSettings& settings, FlowSolver& fluid);

  /// Explicit-structure bound [s]: settings.cfl * h / c with the current rest lengths and the
  /// ambient (outside) fluid's density.
  double stable_dt() const;

  /// Advances fluid and structure by dt from the fluid's current time t: rest lengths at
  /// t + dt/2, one IBFE step, then the outflow through the cavity caps over the step.
  IBFEStepReport step(double dt);

  /// Comma-separated CSV column names (leading comma) and the values for the current state,
  /// for diagnostics.csv: cavity volume, outflow rate and cumulative outflow, structure
  /// kinetic and elastic energy, max speed, min J, inverted elements, interaction points.
  static std::string csv_header();
  void write_csv_values(std::ostream& out, Eigen::Index interaction_points);

  /// sections.csv (planes.json given): "step,t_s" then per plane area, mean, min and max axial
  /// velocity. has_sections() is false without planes.
  bool has_sections() const { return sections_ != nullptr; }
  std::string sections_header() const;
  void write_sections_row(std::ostream& out);

  /// Structure frame (.vtu) at the current state.
  void write_frame(const std::string& path);
  /// Current positions and the structure's boundary faces, for mid-plane frames.
  const geom::Points3& positions() const { return coupling_->positions(); }
  const std::vector<StructureFace>& boundary() const { return boundary_; }

  /// Structure checkpoint (positions, velocities, cumulative outflow); see
  /// structure/structure_checkpoint.hpp.
  void write_checkpoint(const std::string& path) const;
  void read_checkpoint(const std::string& path);

  const IBFECoupling& coupling() const { return *coupling_; }
  Eigen::Index node_count() const { return mesh_.mesh.nodes.rows(); }
  Eigen::Index element_count() const { return mesh_.mesh.tets.rows(); }

 private:
  void update_rest_lengths(double t);
  /// Element health at the current positions from scratch (start and restart; a step reports it).
  void measure_health();

  StructureSettings settings_;
  FlowSolver& fluid_;
  StructureMesh mesh_;
  std::unique_ptr<ElasticModel> model_;
  std::unique_ptr<IBFECoupling> coupling_;
  std::unique_ptr<CavityMonitor> cavity_;
  std::unique_ptr<SectionMonitor> sections_;
  std::vector<StructureFace> boundary_;
  double outflow_rate_ = 0;     ///< [m^3/s], the last step's
  double outflow_volume_ = 0;   ///< [m^3] since t = 0
  ElementHealth health_;        ///< min det F and inverted elements at the current positions
  Eigen::VectorXd lambda_, J_, stretch_;
  std::vector<SectionMeasure> section_values_;
};

}  // namespace gisim::solver
