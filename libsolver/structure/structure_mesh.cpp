#include "libsolver/structure/structure_mesh.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "libgeom/io/vtu_io.hpp"

namespace gisim::solver {

namespace {

[[noreturn]] void field_error(const std::string& source, const std::string& field, const std::string& what) {
  throw std::runtime_error(source + ": field '" + field + "' " + what);
}

}  // namespace

void validate_structure(const StructureMesh& s, const std::string& source) {
  geom::validate_tet_mesh(s.mesh, source);
  const Eigen::Index m = s.mesh.tets.rows();
  if (s.fiber.rows() != m) field_error(source, "fiber", "has " + std::to_string(s.fiber.rows()) + " rows, expected " + std::to_string(m));
  if (s.fiber_kind.size() != m)
    field_error(source, "fiber_kind", "has " + std::to_string(s.fiber_kind.size()) + " values, expected " + std::to_string(m));
  if (s.activation_plane.size() != m)
    field_error(source, "activation_plane", "has " + std::to_string(s.activation_plane.size()) + " values, expected " + std::to_string(m));
  for (Eigen::Index e = 0; e < m; ++e) {
    const std::string cell = "cell " + std::to_string(e) + " ";
    const int kind = s.fiber_kind(e);
    if (kind < 0 || kind > 2) field_error(source, "fiber_kind", cell + "= " + std::to_string(kind) + " (allowed 0, 1, 2)");
    const int plane = s.activation_plane(e);
    if (plane < 0 || plane > kMaxActivationPlane)
      field_error(source, "activation_plane", cell + "= " + std::to_string(plane) + " (allowed 0.." + std::to_string(kMaxActivationPlane) + ")");
    const Eigen::Vector3d a = s.fiber.row(e).transpose();
    if (!a.allFinite()) field_error(source, "fiber", cell + "is not finite");
    const double len = a.norm();
    if (kind > 0 && std::abs(len - 1) > 1e-6) {
      std::ostringstream msg;
      msg << cell << "has length " << len << " (fiber_kind " << kind << " needs a unit vector)";
      field_error(source, "fiber", msg.str());
    }
    if (kind == 0 && len != 0) field_error(source, "fiber", cell + "is nonzero in a cell with fiber_kind 0");
  }
}

StructureMesh read_structure_vtu(const std::string& path) {
  geom::CellFields fields;
  StructureMesh s;
  s.mesh = geom::read_vtu(path, fields);
  const Eigen::Index m = s.mesh.tets.rows();
  const Eigen::VectorXi* kind = fields.find_int("fiber_kind");
  if (!kind) field_error(path, "fiber_kind", "is missing (int cell array)");
  const Eigen::VectorXi* plane = fields.find_int("activation_plane");
  if (!plane) field_error(path, "activation_plane", "is missing (int cell array)");
  const Eigen::MatrixXd* fiber = fields.find_real("fiber");
  if (!fiber) field_error(path, "fiber", "is missing (real cell array with 3 components)");
  if (fiber->cols() != 3) field_error(path, "fiber", "has " + std::to_string(fiber->cols()) + " components, expected 3");
  if (fiber->rows() != m) field_error(path, "fiber", "has " + std::to_string(fiber->rows()) + " rows, expected " + std::to_string(m));
  s.fiber = *fiber;
  s.fiber_kind = *kind;
  s.activation_plane = *plane;
  validate_structure(s, path);
  return s;
}

}  // namespace gisim::solver
