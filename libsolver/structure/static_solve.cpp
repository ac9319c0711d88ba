#include "libsolver/structure/static_solve.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace gisim::solver {

namespace {

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Residual R = f_elastic + f_pressure with fixed components zeroed; returns |R| and the
/// number of inverted elements.
double residual(ElasticModel& model, const PressureLoad& load, const std::vector<char>& fixed, const geom::Points3& x,
                geom::Points3& r, Eigen::Index& inverted) {
  inverted = model.forces(x, r);
  add_pressure_forces(x, load, r);
  double sum = 0;
  for (Eigen::Index i = 0; i < r.rows(); ++i)
    for (int c = 0; c < 3; ++c) {
      if (fixed[static_cast<std::size_t>(3 * i + c)]) r(i, c) = 0;
      sum += r(i, c) * r(i, c);
    }
  return std::sqrt(sum);
}

}  // namespace

std::vector<std::array<int, 3>> oriented_boundary_triangles(const geom::Points3& nodes, const geom::Tets& tets,
                                                            const geom::Triangles& tris) {
  // sorted face -> (tet, opposite node, number of tets sharing it)
  std::map<std::array<int, 3>, std::array<int, 3>> faces;
  for (Eigen::Index e = 0; e < tets.rows(); ++e)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f;
      int k = 0;
      for (int a = 0; a < 4; ++a)
        if (a != skip) f[static_cast<std::size_t>(k++)] = tets(e, a);
      std::sort(f.begin(), f.end());
      auto [it, added] = faces.try_emplace(f, std::array<int, 3>{static_cast<int>(e), tets(e, skip), 0});
      ++it->second[2];
      (void)added;
    }
  std::vector<std::array<int, 3>> out;
  out.reserve(static_cast<std::size_t>(tris.rows()));
  for (Eigen::Index t = 0; t < tris.rows(); ++t) {
    std::array<int, 3> tri{tris(t, 0), tris(t, 1), tris(t, 2)};
    std::array<int, 3> key = tri;
    std::sort(key.begin(), key.end());
    auto it = faces.find(key);
    if (it == faces.end() || it->second[2] != 1)
      throw std::invalid_argument("oriented_boundary_triangles: triangle " + std::to_string(t) +
                                  " is not a boundary face of the tet mesh");
    const Eigen::Vector3d a = nodes.row(tri[0]).transpose(), b = nodes.row(tri[1]).transpose(),
                          c = nodes.row(tri[2]).transpose(), opposite = nodes.row(it->second[1]).transpose();
    if ((b - a).cross(c - a).dot(opposite - a) > 0) std::swap(tri[1], tri[2]);
    out.push_back(tri);
  }
  return out;
}

PressureLoad pressure_on_surface(const geom::TetMesh& mesh, const std::string& surface, double pressure) {
  const int index = mesh.surface_index(surface);
  if (index < 0) throw std::invalid_argument("pressure_on_surface: the mesh has no surface \"" + surface + "\"");
  const Eigen::Index count = (mesh.tri_surface.array() == index).count();
  if (count == 0) throw std::invalid_argument("pressure_on_surface: surface \"" + surface + "\" has no triangles");
  geom::Triangles tris(count, 3);
  for (Eigen::Index t = 0, k = 0; t < mesh.tris.rows(); ++t)
    if (mesh.tri_surface(t) == index) tris.row(k++) = mesh.tris.row(t);
  PressureLoad load;
  load.pressure = pressure;
  load.triangles = oriented_boundary_triangles(mesh.nodes, mesh.tets, tris);
  return load;
}

void add_pressure_forces(const geom::Points3& x, const PressureLoad& load, geom::Points3& f) {
  if (load.pressure == 0) return;
  for (const auto& t : load.triangles) {
    const Eigen::RowVector3d a = x.row(t[0]), b = x.row(t[1]), c = x.row(t[2]);
    const Eigen::RowVector3d area = 0.5 * (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) f.row(t[static_cast<std::size_t>(k)]) -= load.pressure / 3 * area;
  }
}

void append_pressure_stiffness(const geom::Points3& x, const PressureLoad& load,
                               std::vector<Eigen::Triplet<double>>& triplets) {
  if (load.pressure == 0) return;
  for (const auto& t : load.triangles)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d next = x.row(t[static_cast<std::size_t>((k + 1) % 3)]).transpose();
      const Eigen::Vector3d prev = x.row(t[static_cast<std::size_t>((k + 2) % 3)]).transpose();
      const Eigen::Matrix3d dA = 0.5 * (cross_matrix(prev) - cross_matrix(next));  // d(area vector)/dx_k
      for (int i = 0; i < 3; ++i)
        for (int ci = 0; ci < 3; ++ci)
          for (int ck = 0; ck < 3; ++ck)
            triplets.emplace_back(3 * t[static_cast<std::size_t>(i)] + ci, 3 * t[static_cast<std::size_t>(k)] + ck,
                                  load.pressure / 3 * dA(ci, ck));
    }
}

StaticReport solve_static(ElasticModel& model, const std::vector<char>& fixed, const PressureLoad* load,
                          geom::Points3& x, const StaticOptions& options) {
  const Eigen::Index n = model.node_count();
  if (x.rows() != n || fixed.size() != static_cast<std::size_t>(3 * n))
    throw std::invalid_argument("solve_static: x needs N rows and fixed 3 N flags");
  if (options.load_steps < 1) throw std::invalid_argument("solve_static: load_steps must be >= 1");
  std::vector<int> compact(static_cast<std::size_t>(3 * n), -1);
  int free_count = 0;
  for (std::size_t d = 0; d < compact.size(); ++d)
    if (!fixed[d]) compact[d] = free_count++;

  const Eigen::VectorXd lambda_target = model.fiber_rest_lengths();
  PressureLoad step_load;
  if (load) step_load = *load;
  geom::Points3 r(n, 3), x_trial(n, 3), r_trial(n, 3);
  std::vector<Eigen::Triplet<double>> triplets, reduced;
  Eigen::SparseMatrix<double> K(free_count, free_count);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  Eigen::VectorXd rhs(free_count), dx(free_count);
  StaticReport report;
  double reference = 0;

  for (int step = 1; step <= options.load_steps; ++step) {
    const double fraction = static_cast<double>(step) / options.load_steps;
    model.set_fiber_rest_lengths(
        (Eigen::VectorXd::Ones(lambda_target.size()) + fraction * (lambda_target.array() - 1).matrix()));
    step_load.pressure = load ? fraction * load->pressure : 0.0;
    Eigen::Index inverted = 0;
    double norm = residual(model, step_load, fixed, x, r, inverted);
    if (inverted > 0) throw std::invalid_argument("solve_static: the initial guess has inverted elements");
    reference = std::max(reference, norm);
    bool step_converged = false;
    for (int it = 0; it < options.max_newton_iterations; ++it) {
      if (norm <= options.residual_tolerance * reference) {
        step_converged = true;
        break;
      }
      triplets.clear();
      model.append_stiffness(x, triplets);
      append_pressure_stiffness(x, step_load, triplets);
      reduced.clear();
      for (const auto& t : triplets) {
        const int row = compact[static_cast<std::size_t>(t.row())], col = compact[static_cast<std::size_t>(t.col())];
        if (row >= 0 && col >= 0) reduced.emplace_back(row, col, t.value());
      }
      K.setFromTriplets(reduced.begin(), reduced.end());
      lu.compute(K);
      if (lu.info() != Eigen::Success) break;
      for (Eigen::Index i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
          const int d = compact[static_cast<std::size_t>(3 * i + c)];
          if (d >= 0) rhs(d) = r(i, c);
        }
      dx = lu.solve(rhs);
      ++report.newton_iterations;
      double alpha = 1;
      bool accepted = false;
      for (int ls = 0; ls <= options.max_line_search; ++ls, alpha *= 0.5) {
        x_trial = x;
        for (Eigen::Index i = 0; i < n; ++i)
          for (int c = 0; c < 3; ++c) {
            const int d = compact[static_cast<std::size_t>(3 * i + c)];
            if (d >= 0) x_trial(i, c) += alpha * dx(d);
          }
        const double trial_norm = residual(model, step_load, fixed, x_trial, r_trial, inverted);
        if (inverted == 0 && trial_norm < (1 - 1e-4 * alpha) * norm) {
          x.swap(x_trial);
          r.swap(r_trial);
          norm = trial_norm;
          accepted = true;
          break;
        }
      }
      if (!accepted) break;
    }
    if (!step_converged && norm <= options.residual_tolerance * reference) step_converged = true;
    report.residual = norm;
    if (!step_converged) {
      model.set_fiber_rest_lengths(lambda_target);
      report.energy = model.energy(x);
      return report;
    }
  }
  model.set_fiber_rest_lengths(lambda_target);
  report.converged = true;
  report.energy = model.energy(x);
  return report;
}

}  // namespace gisim::solver
