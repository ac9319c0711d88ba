// Static Newton solve of the discrete structure (without fluid):
// a thick tube under internal pressure against the plane-strain radial solution of the same
// constitutive law (quadrature of the radial equilibrium ODE; its incompressible limit is the
// closed-form neo-Hookean tube), and a tube whose circular fibers in one band get
// lambda = 0.7, which narrows in that band only with fiber stretch between lambda and 1.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "libsolver/structure/static_solve.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

/// Plane-strain inflation of a tube A <= R <= B of the matrix law psi = C/2 (I1 - 3) - C ln J
/// + kappa/2 (ln J)^2 (no fibers): deformed radius rho(R), principal stretches rho' and rho/R.
struct RadialTube {
  double A, B, C, kappa;

  double P_r(double lr, double lt) const { return C * lr - C / lr + kappa * std::log(lr * lt) / lr; }
  double P_t(double lr, double lt) const { return C * lt - C / lt + kappa * std::log(lr * lt) / lt; }

  /// Integrates equilibrium dP_r/dR + (P_r - P_t)/R = 0 inward from a traction-free outer
  /// radius b = rho(B) (RK4, `steps` steps); returns {p, a}: the inner pressure (Cauchy) and
  /// inner radius rho(A).
  std::array<double, 2> inflate_from_outer(double b, int steps = 4000) const {
    const double lt = b / B;
    double lo = 0.2, hi = 1.0;  // P_r(lr, lt) = 0 at the outer surface; P_r grows with lr
    for (int it = 0; it < 100; ++it) (P_r(0.5 * (lo + hi), lt) < 0 ? lo : hi) = 0.5 * (lo + hi);
    const double lr = 0.5 * (lo + hi);
    auto rhs = [&](double R, double rho, double drho, double& d_rho, double& d_drho) {
      const double l_r = drho, l_t = rho / R;
      const double dPr_dlr = C + C / (l_r * l_r) + kappa * (1 - std::log(l_r * l_t)) / (l_r * l_r);
      const double dPr_dlt = kappa / (l_r * l_t);
      d_rho = drho;
      d_drho = -((P_r(l_r, l_t) - P_t(l_r, l_t)) / R + dPr_dlt * (drho - l_t) / R) / dPr_dlr;
    };
    double R = B, rho = b, drho = lr;
    const double dR = (A - B) / steps;
    for (int s = 0; s < steps; ++s) {
      double k1a, k1b, k2a, k2b, k3a, k3b, k4a, k4b;
      rhs(R, rho, drho, k1a, k1b);
      rhs(R + dR / 2, rho + dR / 2 * k1a, drho + dR / 2 * k1b, k2a, k2b);
      rhs(R + dR / 2, rho + dR / 2 * k2a, drho + dR / 2 * k2b, k3a, k3b);
      rhs(R + dR, rho + dR * k3a, drho + dR * k3b, k4a, k4b);
      rho += dR / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
      drho += dR / 6 * (k1b + 2 * k2b + 2 * k3b + k4b);
      R += dR;
    }
    return {-P_r(drho, rho / A) / (rho / A), rho};
  }

  /// Inner radius at inner pressure p [Pa] (bisection on the outer radius).
  double inner_radius(double p) const {
    double lo = B, hi = 1.5 * B;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (inflate_from_outer(mid)[0] < p ? lo : hi) = mid;
    }
    return inflate_from_outer(0.5 * (lo + hi))[1];
  }
};

/// Closed-form incompressible neo-Hookean tube (plane strain): p(a) = C int_a^b (l^2 - l^-2)/r dr,
/// l = r / R(r), R(r)^2 = r^2 - a^2 + A^2, b^2 = B^2 + a^2 - A^2 (Simpson quadrature).
double incompressible_pressure(double A, double B, double C, double a) {
  const double b = std::sqrt(B * B + a * a - A * A);
  const int n = 2000;
  auto f = [&](double r) {
    const double l2 = r * r / (r * r - a * a + A * A);
    return C * (l2 - 1 / l2) / r;
  };
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(a + (b - a) * i / n);
  return sum * (b - a) / (3 * n);
}

double mean_inner_radius(const test::Tube& t, const geom::Points3& x, int iz) {
  double sum = 0;
  for (int it = 0; it < t.nt; ++it) sum += x.row(t.node(0, it, iz)).head<2>().norm();
  return sum / t.nt;
}

}  // namespace

TEST(PressureLoad, StiffnessIsTheForceDerivative) {
  test::Tube t = test::make_tube(0.01, 0.015, 0.004, 1, 8, 2);
  const PressureLoad load = pressure_on_surface(t.s.mesh, "cavity", 75);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  geom::Points3 x = t.s.mesh.nodes, dir(x.rows(), 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    x.row(i) += 1e-3 * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    dir.row(i) << u(rng), u(rng), u(rng);
  }
  std::vector<Eigen::Triplet<double>> trip;
  append_pressure_stiffness(x, load, trip);
  const Eigen::Index n = x.rows();
  Eigen::SparseMatrix<double> K(3 * n, 3 * n);
  K.setFromTriplets(trip.begin(), trip.end());
  const double h = 1e-7;
  geom::Points3 fp = geom::Points3::Zero(n, 3), fm = geom::Points3::Zero(n, 3);
  add_pressure_forces(x + h * dir, load, fp);
  add_pressure_forces(x - h * dir, load, fm);
  Eigen::VectorXd v(3 * n), fd(3 * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      v(3 * i + c) = dir(i, c);
      fd(3 * i + c) = -(fp(i, c) - fm(i, c)) / (2 * h);
    }
  const Eigen::VectorXd Kv = K * v;
  EXPECT_LT((Kv - fd).norm(), 1e-7 * Kv.norm());
  // The load pushes the lumen outward: total radial force p * (lumen area).
  geom::Points3 f = geom::Points3::Zero(n, 3);
  add_pressure_forces(t.s.mesh.nodes, load, f);
  double radial = 0;
  for (Eigen::Index i = 0; i < n; ++i) radial += f.row(i).head<2>().dot(t.s.mesh.nodes.row(i).head<2>().normalized());
  const double polygon_area = 8 * 2 * 0.01 * std::sin(M_PI / 8) * 0.004;  // 8 flat facets
  EXPECT_NEAR(radial, 75 * polygon_area * std::cos(M_PI / 8), 1e-9);
}

TEST(StaticTube, RadialReferenceMatchesTheIncompressibleClosedForm) {
  // The ODE reference at kappa = 1e4 C approaches the incompressible tube (error ~ C/kappa).
  const RadialTube ref{0.01, 0.015, 400, 4e6};
  for (double p : {50.0, 100.0}) {
    const double a = ref.inner_radius(p);
    const double p_closed = incompressible_pressure(0.01, 0.015, 400, a);
    EXPECT_NEAR(p_closed, p, 2e-3 * p) << "p = " << p;
  }
}

namespace {

/// Inner radius [m] of the FE tube (nr x nt x 1 plane-strain slice) under pressure p [Pa].
double fe_inner_radius(int nr, int nt, double p, double kappa, StaticReport& rep) {
  const double C = 400;
  test::Tube t = test::make_tube(0.01, 0.015, 0.002, nr, nt, 1);
  std::vector<ElementMaterial> mats(t.s.mesh.tets.rows(), ElementMaterial{C, 0.0, kappa, false});
  t.s.fiber.setZero();
  ElasticModel model(t.s.mesh.nodes, t.s.mesh.tets, t.s.fiber, mats);
  // Plane strain: every z fixed; symmetry planes theta = 0 (y fixed) and 90 deg (x fixed).
  std::vector<char> fixed(static_cast<std::size_t>(3 * t.s.mesh.nodes.rows()), 0);
  for (int iz = 0; iz <= t.nz; ++iz)
    for (int it = 0; it < t.nt; ++it)
      for (int ir = 0; ir <= t.nr; ++ir) {
        const int i = t.node(ir, it, iz);
        fixed[static_cast<std::size_t>(3 * i + 2)] = 1;
        if (it == 0) fixed[static_cast<std::size_t>(3 * i + 1)] = 1;
        if (it == t.nt / 4) fixed[static_cast<std::size_t>(3 * i + 0)] = 1;
      }
  const PressureLoad load = pressure_on_surface(t.s.mesh, "cavity", p);
  geom::Points3 x = t.s.mesh.nodes;
  StaticOptions opt;
  opt.load_steps = 2;
  rep = solve_static(model, fixed, &load, x, opt);
  return mean_inner_radius(t, x, 0);
}

}  // namespace

TEST(StaticTube, ThickTubeUnderInternalPressureMatchesTheRadialSolution) {
  const double A = 0.01, B = 0.015, C = 400, kappa = 10 * C, p = 60;
  const double a_ref = RadialTube{A, B, C, kappa}.inner_radius(p);
  StaticReport coarse_rep, fine_rep;
  const double a_coarse = fe_inner_radius(3, 24, p, kappa, coarse_rep);
  const double a_fine = fe_inner_radius(6, 48, p, kappa, fine_rep);
  ASSERT_TRUE(coarse_rep.converged && fine_rep.converged);
  const double err_coarse = std::abs(a_coarse - a_ref) / (a_ref - A);
  const double err_fine = std::abs(a_fine - a_ref) / (a_ref - A);
  RecordProperty("inner_radius_reference_m", test::sci(a_ref));
  RecordProperty("inner_radius_fe_fine_m", test::sci(a_fine));
  RecordProperty("displacement_error_coarse", test::sci(err_coarse));
  RecordProperty("displacement_error_fine", test::sci(err_fine));
  RecordProperty("newton_iterations_fine", fine_rep.newton_iterations);
  EXPECT_GT(a_ref / A, 1.15);
  EXPECT_LT(err_fine, 0.03);
  test::Tube t = test::make_tube(A, B, 0.002, 2, 8, 1);
  EXPECT_THROW(pressure_on_surface(t.s.mesh, "outer", p), std::invalid_argument);
  // Linear tets: the error falls with the mesh (about second order in the radius).
  EXPECT_LT(err_fine, 0.5 * err_coarse);
}

TEST(StaticTube, NearlyIncompressibleTubeApproachesTheClosedForm) {
  // kappa = 100 C (Poisson ratio 0.495): the FE radius against the incompressible closed form.
  const double A = 0.01, B = 0.015, C = 400, p = 60;
  double lo = A, hi = 1.5 * A;  // closed-form inner radius at p (bisection)
  for (int it = 0; it < 80; ++it) (incompressible_pressure(A, B, C, 0.5 * (lo + hi)) < p ? lo : hi) = 0.5 * (lo + hi);
  const double a_closed = 0.5 * (lo + hi);
  const double a_ref = RadialTube{A, B, C, 100 * C}.inner_radius(p);
  StaticReport rep;
  const double a_fe = fe_inner_radius(12, 96, p, 100 * C, rep);
  ASSERT_TRUE(rep.converged);
  RecordProperty("inner_radius_closed_form_m", test::sci(a_closed));
  RecordProperty("inner_radius_radial_kappa100C_m", test::sci(a_ref));
  RecordProperty("inner_radius_fe_kappa100C_m", test::sci(a_fe));
  RecordProperty("displacement_error_vs_closed_form", test::sci(std::abs(a_fe - a_closed) / (a_closed - A)));
  RecordProperty("displacement_error_vs_radial", test::sci(std::abs(a_fe - a_ref) / (a_ref - A)));
  EXPECT_GT(a_closed / A, 1.15);
  EXPECT_LT(std::abs(a_fe - a_closed) / (a_closed - A), 0.03);
}

TEST(StaticTube, ActivatedBandNarrowsOnlyThere) {
  // Tube r = 10..13 mm, 60 mm long, ends clamped; circular fibers of the band 25 < z < 35 mm
  // get lambda = 0.7 (paper's CM material: C = 400 Pa, C' = 4 kPa; kappa = 40 kPa).
  test::Tube t = test::make_tube(0.01, 0.013, 0.06, 2, 24, 30);
  const geom::Points3 c = test::centroids(t.s.mesh);
  Eigen::VectorXd lambda = Eigen::VectorXd::Ones(t.s.mesh.tets.rows());
  for (Eigen::Index e = 0; e < c.rows(); ++e)
    if (c(e, 2) > 0.025 && c(e, 2) < 0.035) lambda(e) = 0.7;
  ElasticModel model(t.s.mesh.nodes, t.s.mesh.tets, t.s.fiber, element_materials(t.s, MaterialTable{}));
  model.set_fiber_rest_lengths(lambda);
  std::vector<char> fixed(static_cast<std::size_t>(3 * t.s.mesh.nodes.rows()), 0);
  for (int it = 0; it < t.nt; ++it)
    for (int ir = 0; ir <= t.nr; ++ir)
      for (int iz : {0, t.nz})
        for (int k = 0; k < 3; ++k) fixed[static_cast<std::size_t>(3 * t.node(ir, it, iz) + k)] = 1;
  geom::Points3 x = t.s.mesh.nodes;
  StaticOptions opt;
  opt.load_steps = 3;
  const StaticReport rep = solve_static(model, fixed, nullptr, x, opt);
  ASSERT_TRUE(rep.converged) << "residual " << rep.residual;
  const double r_band = mean_inner_radius(t, x, t.nz / 2);     // z = 30 mm
  const double r_near = mean_inner_radius(t, x, t.nz / 6);     // z = 10 mm
  const double r_far = mean_inner_radius(t, x, 5 * t.nz / 6);  // z = 50 mm
  Eigen::VectorXd J, stretch;
  model.element_measures(x, J, stretch);
  double s_min = 1e9, s_max = 0, s_mean = 0;
  int band = 0;
  for (Eigen::Index e = 0; e < c.rows(); ++e)
    if (lambda(e) < 1) {
      s_min = std::min(s_min, stretch(e));
      s_max = std::max(s_max, stretch(e));
      s_mean += stretch(e);
      ++band;
    }
  s_mean /= band;
  const double narrowing = 1 - r_band / t.A;
  RecordProperty("band_inner_radius_over_A", test::sci(r_band / t.A));
  RecordProperty("outside_inner_radius_over_A_z10mm", test::sci(r_near / t.A));
  RecordProperty("outside_inner_radius_over_A_z50mm", test::sci(r_far / t.A));
  RecordProperty("band_fiber_stretch_min", test::sci(s_min));
  RecordProperty("band_fiber_stretch_mean", test::sci(s_mean));
  RecordProperty("band_fiber_stretch_max", test::sci(s_max));
  RecordProperty("min_J", test::sci(J.minCoeff()));
  RecordProperty("newton_iterations", rep.newton_iterations);
  EXPECT_GT(narrowing, 0.1);
  // 15 mm from the band the lumen keeps its radius: less than a tenth of the band's change.
  EXPECT_LT(std::abs(1 - r_near / t.A), 0.1 * narrowing);
  EXPECT_LT(std::abs(1 - r_far / t.A), 0.1 * narrowing);
  // Steady fiber stretch between the rest length and 1: the matrix holds the fibers back.
  EXPECT_GT(s_min, 0.7);
  EXPECT_LT(s_max, 1.0);
}
