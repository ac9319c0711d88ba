#include "libsolver/structure/material.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "libgeom/core/json_reader.hpp"

namespace gisim::solver {

const LayerMaterial& MaterialTable::of(const std::string& layer) const {
  for (const auto& [name, m] : layers)
    if (name == layer) return m;
  return fallback;
}

namespace {

using core::between;

LayerMaterial parse_layer(core::JsonReader f, const LayerMaterial& base) {
  LayerMaterial m;
  m.matrix_modulus = f.number("matrix_modulus", base.matrix_modulus, between(1e-6, 1e12, "Pa"));
  m.fiber_modulus = f.number("fiber_modulus", base.fiber_modulus, between(0, 1e12, "Pa"));
  m.bulk_modulus = f.number("bulk_modulus", base.bulk_modulus, between(0, 1e15, "Pa"));
  m.fiber_tension_only = f.boolean("fiber_tension_only", base.fiber_tension_only);
  f.finish();
  return m;
}

}  // namespace

MaterialTable parse_material_table(core::JsonReader root) {
  MaterialTable table;
  table.fallback = parse_layer(root.object_or_empty("default"), table.fallback);
  core::JsonReader layers = root.object_or_empty("layers");
  for (auto it = layers.source().begin(); it != layers.source().end(); ++it) {
    if (it.key().empty())
      throw core::InputError(
          core::field_message(layers.file(), layers.path() + ".\"\"", it.value(), "a layer name must not be empty"));
    table.layers.emplace_back(it.key(), parse_layer(layers.object(it.key()), table.fallback));
  }
  root.finish();
  return table;
}

nlohmann::json to_json(const MaterialTable& table) {
  auto layer = [](const LayerMaterial& m) {
    return nlohmann::json{{"matrix_modulus", m.matrix_modulus},
                          {"fiber_modulus", m.fiber_modulus},
                          {"bulk_modulus", m.bulk_modulus},
                          {"fiber_tension_only", m.fiber_tension_only}};
  };
  nlohmann::json j{{"default", layer(table.fallback)}, {"layers", nlohmann::json::object()}};
  for (const auto& [name, m] : table.layers) j["layers"][name] = layer(m);
  return j;
}

MaterialTable load_material_table(const std::string& path) {
  const nlohmann::json j = core::load_json(path);
  return parse_material_table(core::JsonReader(j, path));
}

double strain_energy_density(const Eigen::Matrix3d& F, const Eigen::Vector3d& a, double lambda,
                             const ElementMaterial& m) {
  const double J = F.determinant();
  if (!(J > 0)) return std::numeric_limits<double>::infinity();
  const double lnJ = std::log(J);
  double psi =
      0.5 * m.matrix_modulus * (F.squaredNorm() - 3) - m.matrix_modulus * lnJ + 0.5 * m.bulk_modulus * lnJ * lnJ;
  if (m.fiber_modulus > 0) {
    const double s = (F * a).norm();
    if (!(m.fiber_tension_only && s < lambda)) {
      const double e = s / lambda - 1;
      psi += 0.5 * m.fiber_modulus * e * e;
    }
  }
  return psi;
}

double strain_energy_rest_length_derivative(const Eigen::Matrix3d& F, const Eigen::Vector3d& a, double lambda,
                                            const ElementMaterial& m) {
  if (!(m.fiber_modulus > 0)) return 0;
  const double s = (F * a).norm();
  if (m.fiber_tension_only && s < lambda) return 0;
  return -m.fiber_modulus * (s / lambda - 1) * s / (lambda * lambda);
}

Eigen::Matrix3d first_piola_kirchhoff(const Eigen::Matrix3d& F, const Eigen::Vector3d& a, double lambda,
                                      const ElementMaterial& m) {
  const double J = F.determinant();
  const Eigen::Matrix3d G = F.inverse().transpose();
  Eigen::Matrix3d P = m.matrix_modulus * F + (m.bulk_modulus * std::log(J) - m.matrix_modulus) * G;
  if (m.fiber_modulus > 0) {
    const Eigen::Vector3d Fa = F * a;
    const double s = Fa.norm();
    if (!(m.fiber_tension_only && s < lambda) && s > 0) {
      const double g = m.fiber_modulus * (1 / (lambda * lambda) - 1 / (lambda * s));
      P += g * Fa * a.transpose();
    }
  }
  return P;
}

Eigen::Matrix<double, 9, 9> first_piola_kirchhoff_tangent(const Eigen::Matrix3d& F, const Eigen::Vector3d& a,
                                                          double lambda, const ElementMaterial& m) {
  const double J = F.determinant();
  const Eigen::Matrix3d G = F.inverse().transpose();
  const double C = m.matrix_modulus, kappa = m.bulk_modulus;
  const double cross = kappa * std::log(J) - C;  // coefficient of F^-T in P
  Eigen::Matrix<double, 9, 9> A;
  for (int i = 0; i < 3; ++i)
    for (int J_ = 0; J_ < 3; ++J_)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L)
          A(3 * i + J_, 3 * k + L) =
              (i == k && J_ == L ? C : 0.0) + kappa * G(i, J_) * G(k, L) - cross * G(i, L) * G(k, J_);
  if (m.fiber_modulus > 0) {
    const Eigen::Vector3d Fa = F * a;
    const double s = Fa.norm();
    if (!(m.fiber_tension_only && s < lambda) && s > 0) {
      const double g = m.fiber_modulus * (1 / (lambda * lambda) - 1 / (lambda * s));
      const double dg_ds_over_s = m.fiber_modulus / (lambda * s * s * s);
      for (int i = 0; i < 3; ++i)
        for (int J_ = 0; J_ < 3; ++J_)
          for (int k = 0; k < 3; ++k)
            for (int L = 0; L < 3; ++L)
              A(3 * i + J_, 3 * k + L) +=
                  (i == k ? g * a(J_) * a(L) : 0.0) + dg_ds_over_s * Fa(i) * a(J_) * Fa(k) * a(L);
    }
  }
  return A;
}

}  // namespace gisim::solver
