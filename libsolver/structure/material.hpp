#pragma once
// Fiber-reinforced hyperelastic material of the stomach wall (paper, section 3.3, eq. 7),
// per layer, with a volumetric term that keeps the solid nearly incompressible.
//
// Strain energy per reference volume [J/m^3 = Pa], F the deformation gradient, J = det F,
// I1 = tr(F^T F), I4 = |F a|^2 for the element's unit fiber a, s = sqrt(I4) the fiber stretch:
//
//   psi = C/2 (I1 - 3) - C ln J                    matrix (compressible neo-Hookean)
//       + kappa/2 (ln J)^2                         volumetric
//       + C'/2 (s/lambda - 1)^2                    fiber, rest length lambda (eq. 7)
//
//   P = dpsi/dF = C (F - F^-T) + kappa ln J F^-T + C'/(lambda s) (s/lambda - 1) F a (x) a.
//
// Why "- C ln J": eq. 7's C/2 (I1 - 3) alone gives P = C F, i.e. a stress C I in the reference
// state, which would push boundary nodes before anything happens. The -C ln J term cancels it
// (P(I) = 0) and only adds a pressure-like part that the incompressible fluid absorbs anyway;
// the deviatoric response is eq. 7's. kappa ln J F^-T is IBAMR's dilatational term
// (beta ln J F^-T). Small-strain moduli: shear mu = C, Lame lambda_L = kappa; along the
// fiber the extra stiffness is C'/lambda^2.
//
// Stable time step: an explicit structure update resolves the fastest elastic wave,
// c = sqrt((kappa + 2 C + C'/lambda_min^2) / rho), so dt <= h / c.
// kappa therefore trades incompressibility against time step: with the defaults
// (C = 400 Pa, C' = 4 kPa, kappa = 40 kPa, rho = 1000 kg/m^3, lambda_min = 0.5) c = 7.5 m/s
// and dt <= 3.3e-4 s at h = 2.5 mm; kappa = 400 kPa would cut dt by about 3.
//
// Fibers in compression (s < lambda): by default they resist compression as eq. 7 is written
// (a quadratic well about the rest length, as in Kou et al.'s esophagus model). With
// fiber_tension_only = true the fiber term is zero for s < lambda (a slack fiber; the energy
// stays C^1 because the quadratic has zero slope at s = lambda).
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "libgeom/core/json_reader.hpp"

namespace gisim::solver {

struct LayerMaterial {
  double matrix_modulus = 400;      ///< C [Pa] (paper: 0.4 kPa for CM and LM)
  double fiber_modulus = 4000;      ///< C' [Pa] (paper: 4.0 kPa); unused in cells without fibers
  double bulk_modulus = 40000;      ///< kappa [Pa], volumetric term kappa/2 (ln J)^2
  bool fiber_tension_only = false;  ///< true: fibers carry no compression (s < lambda)
};

/// Materials by layer name; layers not listed use `fallback`.
struct MaterialTable {
  LayerMaterial fallback;
  std::vector<std::pair<std::string, LayerMaterial>> layers;
  const LayerMaterial& of(const std::string& layer) const;
};

/// Parses a material block
///   {"default": {...}, "layers": {"CM": {"matrix_modulus": 400, "fiber_modulus": 4000,
///    "bulk_modulus": 40000, "fiber_tension_only": false}, ...}}
/// (the object `block` reads, a whole file or a case's "materials"). Every key optional, each
/// default the struct's; unknown keys, non-finite or out-of-range values throw
/// core::InputError "FILE: field 'a.b' = VALUE: what is allowed". Moduli in Pa.
MaterialTable parse_material_table(core::JsonReader block);

/// Reads a material file (the block above at the root).
MaterialTable load_material_table(const std::string& path);

/// The table in the format parse_material_table reads, every value explicit.
nlohmann::json to_json(const MaterialTable& table);

/// Per-element material constants in the form the force loops use.
struct ElementMaterial {
  double matrix_modulus = 0;  ///< C [Pa]
  double fiber_modulus = 0;   ///< C' [Pa]; 0 for cells without a fiber
  double bulk_modulus = 0;    ///< kappa [Pa]
  bool fiber_tension_only = false;
};

/// psi(F) [Pa] for fiber a (unit, or zero with fiber_modulus ignored), rest length lambda.
/// Returns +infinity for det F <= 0.
double strain_energy_density(const Eigen::Matrix3d& F, const Eigen::Vector3d& a, double lambda,
                             const ElementMaterial& m);

/// dpsi/dlambda [Pa] at fixed F: the fiber term's -C' (s/lambda - 1) s/lambda^2 (0 without a fiber
/// or for a slack tension-only fiber). Times d lambda/dt it is the power the activation puts into
/// the stored energy.
double strain_energy_rest_length_derivative(const Eigen::Matrix3d& F, const Eigen::Vector3d& a, double lambda,
                                            const ElementMaterial& m);

/// First Piola-Kirchhoff stress P = dpsi/dF [Pa]. Requires det F > 0.
Eigen::Matrix3d first_piola_kirchhoff(const Eigen::Matrix3d& F, const Eigen::Vector3d& a, double lambda,
                                      const ElementMaterial& m);

/// Material tangent A = dP/dF [Pa] as a 9 x 9 matrix, A(3 i + J, 3 k + L) = dP_iJ / dF_kL
/// (row-major flattening of P and F). Requires det F > 0.
Eigen::Matrix<double, 9, 9> first_piola_kirchhoff_tangent(const Eigen::Matrix3d& F, const Eigen::Vector3d& a,
                                                          double lambda, const ElementMaterial& m);

}  // namespace gisim::solver
