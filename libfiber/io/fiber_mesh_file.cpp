#include "libfiber/io/fiber_mesh_file.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "libgeom/core/json_reader.hpp"
#include "libgeom/io/vtu_io.hpp"

namespace gisim::fiber {

namespace {

namespace names = fiber_mesh_fields;

[[noreturn]] void fail(const std::string& source, const std::string& field, const nlohmann::json& value,
                       const std::string& allowed) {
  throw core::InputError(core::field_message(source, field, value, allowed));
}

std::string cell(const char* name, Eigen::Index e) { return std::string(name) + "[" + std::to_string(e) + "]"; }

// JSON numbers cannot hold inf or nan: spell them for the message.
nlohmann::json number_json(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(std::to_string(x));
}

void check_count(const std::string& source, const char* name, Eigen::Index rows, Eigen::Index m) {
  if (rows != m)
    fail(source, name, std::to_string(rows) + " values", "must have one value per cell (" + std::to_string(m) + ")");
}

void check_finite(const std::string& source, const char* name, const Eigen::VectorXd& v) {
  for (Eigen::Index e = 0; e < v.size(); ++e)
    if (!std::isfinite(v(e))) fail(source, cell(name, e), number_json(v(e)), "must be finite");
}

}  // namespace

FiberMesh make_fiber_mesh(const geom::TetMesh& mesh, const FiberField& field) {
  return FiberMesh{
      mesh, field.fiber, field.fiber_kind, field.activation.plane, field.activation.distance, field.arc_length};
}

void check_fiber_mesh(const FiberMesh& f, const std::string& source) {
  const Eigen::Index m = f.mesh.tets.rows();
  check_count(source, names::kFiber, f.fiber.rows(), m);
  check_count(source, names::kFiberKind, f.fiber_kind.size(), m);
  check_count(source, names::kActivationPlane, f.activation_plane.size(), m);
  check_count(source, names::kPlaneDistance, f.plane_distance.size(), m);
  check_count(source, names::kArcLength, f.arc_length.size(), m);
  for (Eigen::Index e = 0; e < m; ++e) {
    const int kind = f.fiber_kind(e);
    if (kind < int(FiberKind::none) || kind > int(FiberKind::longitudinal))
      fail(source, cell(names::kFiberKind, e), kind, "must be 0 (none), 1 (circular) or 2 (longitudinal)");
    const int plane = f.activation_plane(e);
    if (plane < 0 || plane > kMaxActivationPlane)
      fail(source, cell(names::kActivationPlane, e), plane,
           "must be 0 (none) or a plane in 1.." + std::to_string(kMaxActivationPlane));
    const Eigen::Vector3d a = f.fiber.row(e).transpose();
    const nlohmann::json a_json = {number_json(a.x()), number_json(a.y()), number_json(a.z())};
    if (!a.allFinite()) fail(source, cell(names::kFiber, e), a_json, "must be finite");
    if (kind > 0 && std::abs(a.norm() - 1) > 1e-6)
      fail(source, cell(names::kFiber, e), a_json,
           "must be a unit vector (length 1 within 1e-6) where fiber_kind is " + std::to_string(kind));
    if (kind == 0 && a.norm() != 0) fail(source, cell(names::kFiber, e), a_json, "must be zero where fiber_kind is 0");
  }
  check_finite(source, names::kPlaneDistance, f.plane_distance);
  check_finite(source, names::kArcLength, f.arc_length);
}

void write_fiber_mesh(const std::string& path, const FiberMesh& f) {
  check_fiber_mesh(f, path);
  geom::CellFields fields;
  fields.ints.emplace_back(names::kFiberKind, f.fiber_kind);
  fields.ints.emplace_back(names::kActivationPlane, f.activation_plane);
  fields.reals.emplace_back(names::kFiber, Eigen::MatrixXd(f.fiber));
  fields.reals.emplace_back(names::kPlaneDistance, Eigen::MatrixXd(f.plane_distance));
  fields.reals.emplace_back(names::kArcLength, Eigen::MatrixXd(f.arc_length));
  geom::write_vtu(path, f.mesh, fields);
}

FiberMesh read_fiber_mesh(const std::string& path) {
  geom::CellFields fields;
  FiberMesh f;
  try {
    f.mesh = geom::read_vtu(path, fields);
  } catch (const core::InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // The mesh reader names the file and what is wrong with it: bad input, like the fields.
    throw core::InputError(e.what());
  }
  auto ints = [&](const char* name) {
    const Eigen::VectorXi* v = fields.find_int(name);
    if (!v) fail(path, name, nlohmann::json(nlohmann::json::value_t::discarded), "required: an int cell array");
    return *v;
  };
  auto reals = [&](const char* name, Eigen::Index width) {
    const Eigen::MatrixXd* v = fields.find_real(name);
    if (!v)
      fail(path, name, nlohmann::json(nlohmann::json::value_t::discarded),
           "required: a real cell array of width " + std::to_string(width));
    if (v->cols() != width)
      fail(path, name, std::to_string(v->cols()) + " components", "must have " + std::to_string(width) + " per cell");
    return *v;
  };
  f.fiber_kind = ints(names::kFiberKind);
  f.activation_plane = ints(names::kActivationPlane);
  f.fiber = reals(names::kFiber, 3);
  f.plane_distance = reals(names::kPlaneDistance, 1).col(0);
  f.arc_length = reals(names::kArcLength, 1).col(0);
  check_fiber_mesh(f, path);
  return f;
}

}  // namespace gisim::fiber
