#include "libsolver/run/immersed_structure.hpp"

#include <cmath>
#include <stdexcept>

#include "libsolver/structure/structure_checkpoint.hpp"
#include "libsolver/structure/structure_output.hpp"

namespace gisim::solver {

ImmersedStructure::ImmersedStructure(const StructureSettings& settings, FlowSolver& fluid)
    : settings_(settings), fluid_(fluid), mesh_(read_structure_vtu(settings.mesh)) {
  model_ = std::make_unique<ElasticModel>(mesh_.mesh.nodes, mesh_.mesh.tets, mesh_.fiber,
                                          element_materials(mesh_, settings.materials));
  update_rest_lengths(fluid.state().time);
  coupling_ = std::make_unique<IBFECoupling>(fluid, *model_, settings.coupling);
  const double h = fluid.grid().h;
  if (!settings.cavity_layers.empty()) {
    cavity_ = std::make_unique<CavityMonitor>(mesh_.mesh, settings.cavity_layers, h, settings.mesh);
    if (!settings.sections.empty())
      sections_ = std::make_unique<SectionMonitor>(geom::read_planes_file(settings.sections).planes, cavity_->wall(), mesh_.mesh.nodes, h);
  } else if (!settings.sections.empty()) {
    throw std::runtime_error(settings.mesh + ": structure.sections needs structure.cavity_layers (the wall the sections cut)");
  }
  boundary_ = boundary_faces(mesh_.mesh.nodes, mesh_.mesh.tets);
  measure_health();
}

void ImmersedStructure::measure_health() {
  model_->element_measures(coupling_->positions(), J_, stretch_);
  health_ = element_health(J_);
}

void ImmersedStructure::update_rest_lengths(double t) {
  settings_.activation.element_rest_lengths(mesh_.activation_plane, t, lambda_);
  model_->set_fiber_rest_lengths(lambda_);
}

double ImmersedStructure::stable_dt() const {
  return settings_.cfl * coupling_->structure_dt(fluid_.parameters().fluids[1].density);
}

IBFEStepReport ImmersedStructure::step(double dt) {
  update_rest_lengths(fluid_.state().time + 0.5 * dt);
  const IBFEStepReport report = coupling_->step(dt);
  health_ = {report.min_J, report.inverted};
  if (cavity_) {
    outflow_rate_ = cavity_->outflow_rate(coupling_->midpoint_positions(), coupling_->velocities(),
                                          coupling_->midpoint_fluid_velocity(), coupling_->interaction());
    outflow_volume_ += dt * outflow_rate_;
  }
  return report;
}

std::string ImmersedStructure::csv_header() {
  return ",cavity_volume_m3,outflow_rate_m3_s,outflow_m3,structure_kinetic_energy_J,elastic_energy_J,"
         "structure_max_speed_m_s,min_J,inverted_elements,interaction_points";
}

void ImmersedStructure::write_csv_values(std::ostream& out, Eigen::Index interaction_points) {
  const double density = fluid_.parameters().fluids[1].density;
  out << ',' << (cavity_ ? cavity_->volume(coupling_->positions()) : NAN) << ',' << outflow_rate_ << ',' << outflow_volume_
      << ',' << coupling_->structure_kinetic_energy(density) << ',' << coupling_->elastic_energy() << ','
      << coupling_->velocities().rowwise().norm().maxCoeff() << ',' << health_.min_J << ',' << health_.inverted << ','
      << interaction_points;
}

std::string ImmersedStructure::sections_header() const {
  std::string h = "step,t_s";
  for (const geom::SectionPlane& p : sections_->planes()) {
    const std::string i = std::to_string(p.index);
    h += ",area_" + i + "_m2,axial_mean_" + i + "_m_s,axial_min_" + i + "_m_s,axial_max_" + i + "_m_s";
  }
  return h;
}

void ImmersedStructure::write_sections_row(std::ostream& out) {
  // The current state's fluid velocity: after a step its ghosts are filled.
  sections_->measure(coupling_->positions(), fluid_.state().velocity, coupling_->interaction(), section_values_);
  out << fluid_.state().step << ',' << fluid_.state().time;
  for (const SectionMeasure& m : section_values_)
    out << ',' << m.area << ',' << m.axial_mean << ',' << m.axial_min << ',' << m.axial_max;
  out << '\n';
}

void ImmersedStructure::write_frame(const std::string& path) {
  model_->element_measures(coupling_->positions(), J_, stretch_);
  StructureFrame frame;
  frame.time = fluid_.state().time;
  frame.reference = &mesh_.mesh;
  frame.positions = &coupling_->positions();
  frame.velocities = &coupling_->velocities();
  frame.lambda = &model_->fiber_rest_lengths();
  frame.J = &J_;
  frame.fiber_stretch = &stretch_;
  frame.activation_plane = &mesh_.activation_plane;
  write_structure_vtu(path, frame);
}

void ImmersedStructure::write_checkpoint(const std::string& path) const {
  write_structure_checkpoint(path, coupling_->positions(), coupling_->velocities(), {outflow_volume_, outflow_rate_});
}

void ImmersedStructure::read_checkpoint(const std::string& path) {
  std::vector<double> accumulated;
  read_structure_checkpoint(path, node_count(), coupling_->positions(), coupling_->velocities(), &accumulated);
  if (accumulated.size() != 2) throw std::runtime_error(path + ": structure checkpoint lacks the run's outflow record");
  outflow_volume_ = accumulated[0];
  outflow_rate_ = accumulated[1];
  update_rest_lengths(fluid_.state().time);
  measure_health();
}

}  // namespace gisim::solver
