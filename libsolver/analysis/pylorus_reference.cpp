#include "libsolver/analysis/pylorus_reference.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "libgeom/io/planes_file.hpp"
#include "libsolver/coupling/mac_interaction.hpp"
#include "libsolver/monitor/cavity_monitor.hpp"
#include "libsolver/monitor/section_monitor.hpp"
#include "libsolver/structure/elastic_model.hpp"
#include "libsolver/structure/structure_mesh.hpp"

namespace gisim::solver {

namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

/// The part of the structure the static solve moves: the elements with a free node, their
/// nodes (local numbering) and which of those are fixed.
struct FreePart {
  std::vector<int> elements;     ///< global element ids
  std::vector<int> nodes;        ///< global node id of each local node
  std::vector<char> node_fixed;  ///< per local node
  int free_nodes = 0;
};

FreePart free_part(const geom::TetMesh& mesh, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Index n = mesh.nodes.rows();
  std::vector<char> is_free(static_cast<std::size_t>(n), 0);
  FreePart part;
  for (Eigen::Index i = 0; i < n; ++i)
    if ((mesh.nodes.row(i).transpose() - centre).norm() <= radius) {
      is_free[static_cast<std::size_t>(i)] = 1;
      ++part.free_nodes;
    }
  std::vector<int> local(static_cast<std::size_t>(n), -1);
  for (Eigen::Index e = 0; e < mesh.tets.rows(); ++e) {
    bool touches = false;
    for (int a = 0; a < 4; ++a) touches = touches || is_free[static_cast<std::size_t>(mesh.tets(e, a))];
    if (!touches) continue;
    part.elements.push_back(static_cast<int>(e));
    for (int a = 0; a < 4; ++a) {
      const int g = mesh.tets(e, a);
      if (local[static_cast<std::size_t>(g)] >= 0) continue;
      local[static_cast<std::size_t>(g)] = static_cast<int>(part.nodes.size());
      part.nodes.push_back(g);
      part.node_fixed.push_back(is_free[static_cast<std::size_t>(g)] ? 0 : 1);
    }
  }
  // Every connected piece must be held by fixed nodes, or the solve has rigid modes. Three
  // fixed nodes per piece is a necessary condition only, but a ball cut out of a wall leaves
  // hundreds on its rim; a piece with none is the whole structure inside the ball.
  std::vector<int> parent(part.nodes.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const int e : part.elements)
    for (int a = 1; a < 4; ++a) {
      const int r0 = find_root(parent, local[static_cast<std::size_t>(mesh.tets(e, 0))]);
      const int r1 = find_root(parent, local[static_cast<std::size_t>(mesh.tets(e, a))]);
      if (r0 != r1) parent[static_cast<std::size_t>(r1)] = r0;
    }
  std::vector<int> anchors(part.nodes.size(), 0);
  for (std::size_t i = 0; i < part.nodes.size(); ++i)
    if (part.node_fixed[i]) ++anchors[static_cast<std::size_t>(find_root(parent, static_cast<int>(i)))];
  for (std::size_t i = 0; i < part.nodes.size(); ++i)
    if (anchors[static_cast<std::size_t>(find_root(parent, static_cast<int>(i)))] < 3)
      throw std::invalid_argument("static_section_area: a piece of the wall within the free radius " +
                                  std::to_string(radius) + " m has fewer than 3 fixed nodes (it would float)");
  return part;
}

/// The lumen area of the monitor's one plane at positions x (the velocity is not used: zero).
double lumen_area(SectionMonitor& monitor, const geom::Points3& x, const FaceField& zero,
                  const MacInteraction& interaction) {
  std::vector<SectionMeasure> out;
  monitor.measure(x, zero, interaction, out);
  return out.at(0).area;
}

}  // namespace

SectionReference static_section_area(const Case& c, int plane, double t, const SectionReferenceOptions& options) {
  if (!c.structure)
    throw core::InputError(c.source + ": field 'structure' = null: a structure is needed for a wall reference");
  const StructureSettings& st = *c.structure;
  if (st.sections.empty())
    throw core::InputError(c.source +
                           ": field 'structure.sections' = \"\": a planes file is needed for a section area");
  if (st.cavity_layers.empty())
    throw core::InputError(c.source +
                           ": field 'structure.cavity_layers' = []: the layers bounding the lumen are needed");
  if (!(options.free_radius > 0)) throw std::invalid_argument("static_section_area: free_radius must be positive");

  const geom::PlanesFile planes = geom::read_planes_file(st.sections);
  const auto it = std::find_if(planes.planes.begin(), planes.planes.end(),
                               [plane](const geom::SectionPlane& p) { return p.index == plane; });
  if (it == planes.planes.end())
    throw core::InputError(st.sections + ": field 'planes' = " + std::to_string(planes.planes.size()) +
                           " planes: plane " + std::to_string(plane) + " is needed");
  const geom::SectionPlane& section = *it;

  const StructureMesh s = read_structure_vtu(st.mesh);
  const geom::TetMesh& mesh = s.mesh;
  const double h = c.flow.grid.h;
  const CavityMonitor cavity(mesh, st.cavity_layers, h, st.mesh);
  SectionMonitor monitor({section}, cavity.wall(), mesh.nodes, h);
  if (monitor.planes().empty())
    throw core::InputError(st.sections + ": field 'planes[" + std::to_string(it - planes.planes.begin()) +
                           "]' = plane " + std::to_string(plane) + ": does not cut the inner wall of " + st.mesh);
  // The run's grid holds the structure, so the monitor's velocity samples (zero here) stay
  // inside it.
  FaceField zero;
  zero.resize(c.flow.grid);
  const MacInteraction interaction(c.flow.grid, st.coupling.kernel);

  SectionReference ref;
  ref.rest_area_m2 = lumen_area(monitor, mesh.nodes, zero, interaction);

  const FreePart part =
      free_part(mesh, section.origin, options.free_radius * std::max(section.semi_major, section.semi_minor));
  ref.free_nodes = part.free_nodes;
  const Eigen::Index nodes = static_cast<Eigen::Index>(part.nodes.size());
  const Eigen::Index elements = static_cast<Eigen::Index>(part.elements.size());
  std::vector<int> local(static_cast<std::size_t>(mesh.nodes.rows()), -1);
  geom::Points3 reference(nodes, 3);
  for (Eigen::Index i = 0; i < nodes; ++i) {
    local[static_cast<std::size_t>(part.nodes[static_cast<std::size_t>(i)])] = static_cast<int>(i);
    reference.row(i) = mesh.nodes.row(part.nodes[static_cast<std::size_t>(i)]);
  }
  const std::vector<ElementMaterial> all_materials = element_materials(s, st.materials);
  Eigen::VectorXd all_lambda;
  st.activation.element_rest_lengths(s.activation_plane, t, all_lambda);
  geom::Tets tets(elements, 4);
  geom::Points3 fiber(elements, 3);
  std::vector<ElementMaterial> materials;
  materials.reserve(static_cast<std::size_t>(elements));
  Eigen::VectorXd lambda(elements);
  for (Eigen::Index k = 0; k < elements; ++k) {
    const int e = part.elements[static_cast<std::size_t>(k)];
    for (int a = 0; a < 4; ++a) tets(k, a) = local[static_cast<std::size_t>(mesh.tets(e, a))];
    fiber.row(k) = s.fiber.row(e);
    materials.push_back(all_materials[static_cast<std::size_t>(e)]);
    lambda(k) = all_lambda(e);
  }
  ElasticModel model(reference, tets, fiber, std::move(materials));
  model.set_fiber_rest_lengths(lambda);
  std::vector<char> fixed(static_cast<std::size_t>(3 * nodes), 0);
  for (Eigen::Index i = 0; i < nodes; ++i)
    for (int k = 0; k < 3; ++k)
      fixed[static_cast<std::size_t>(3 * i + k)] = part.node_fixed[static_cast<std::size_t>(i)];

  geom::Points3 x = reference;
  StaticOptions solver = options.solver;
  for (;;) {
    x = reference;
    const StaticReport report = solve_static(model, fixed, nullptr, x, solver);
    ref.converged = report.converged;
    ref.load_steps = solver.load_steps;
    ref.newton_iterations = report.newton_iterations;
    if (report.converged || 2 * solver.load_steps > options.max_load_steps) break;
    solver.load_steps *= 2;
  }

  geom::Points3 deformed = mesh.nodes;
  for (Eigen::Index i = 0; i < nodes; ++i) deformed.row(part.nodes[static_cast<std::size_t>(i)]) = x.row(i);
  ref.static_area_m2 = lumen_area(monitor, deformed, zero, interaction);
  return ref;
}

}  // namespace gisim::solver
