// Coupled IBFE runs of an open-ended thick tube (with fluid; Kou
// et al. 2017 validated their IBFE the same way). The tube r = 4..7 mm is mirror-symmetric
// about z = 0 (make_tube's upper half plus its mirror image, so a pressure on the open lumen
// has no net force), neo-Hookean matrix C = 400 Pa with kappa = 10 C (a tenth of the default,
// for a 3x larger explicit step; the static references use the same kappa), immersed in and
// filled with fluid (rho = 1000, mu = 0.1 Pa s: the elastic oscillation dies out within about
// two periods) in a periodic box, h = 1.25 mm (wall 2.4 cells), gravity off, nothing clamped.
// The static references constrain only the six rigid motions, reaction-free by symmetry.
//
// 1. A uniform pressure of 40 Pa on the inner surface dilates the tube by 8% of A. The steady
//    mean inner radius of the mid-section agrees within 3% of the radial displacement with the
//    static Newton solve of the same FE model and load without fluid (measured 1.2% after 800
//    steps). Why not tighter: the fluid keeps the solid's volume while the wall moves, so the
//    compressible static answer is reached only by a slow creep through the smoothed interface
//    velocity (2.1% low after 450 steps, 1.2% after 800; the open ends lag more and are only
//    recorded). The tube does not drift.
// 2. Circular fibers of the band |z| < 2 mm of a 24 mm tube get lambda = 0.7 (C' = 4 kPa):
//    the band narrows by about a third, the lumen 7 mm beyond the band keeps its radius, and
//    the band's narrowing and fiber stretch match the static solve of the same open tube
//    (StaticTube.ActivatedBandNarrowsOnlyThere clamps its ends instead).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "libsolver/coupling/ibfe_coupling.hpp"
#include "libsolver/structure/static_solve.hpp"
#include "../support.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

/// Open tube A <= r <= B, -L/2 <= z <= L/2, mirror-symmetric about z = 0: make_tube's half
/// 0 <= z <= L/2 (nz_half layers) and its mirror image, sharing the z = 0 nodes. Fibers e_theta.
struct SymmetricTube {
  test::Tube half;
  StructureMesh s;
  /// Node (ir, it) of layer iz in -nz_half..nz_half.
  int node(int ir, int it, int iz) const {
    if (iz >= 0) return half.node(ir, it, iz);
    const int n0 = static_cast<int>(half.s.mesh.nodes.rows()), ring = (half.nr + 1) * half.nt;
    return n0 + half.node(ir, it, -iz) - ring;
  }
};

SymmetricTube make_symmetric_tube(double A, double B, double L, int nr, int nt, int nz_half) {
  SymmetricTube t;
  t.half = test::make_tube(A, B, L / 2, nr, nt, nz_half);
  const geom::TetMesh& h = t.half.s.mesh;
  const Eigen::Index n0 = h.nodes.rows(), ring = (nr + 1) * nt, m0 = h.tets.rows(), k0 = h.tris.rows();
  geom::TetMesh& m = t.s.mesh;
  m.nodes.resize(2 * n0 - ring, 3);
  m.nodes.topRows(n0) = h.nodes;
  m.nodes.bottomRows(n0 - ring) = h.nodes.bottomRows(n0 - ring);
  m.nodes.bottomRows(n0 - ring).col(2) *= -1;
  auto image = [&](int i) { return i < ring ? i : static_cast<int>(n0 + i - ring); };
  m.tets.resize(2 * m0, 4);
  m.tets.topRows(m0) = h.tets;
  for (Eigen::Index e = 0; e < m0; ++e)  // the mirror flips orientation: swap two nodes
    m.tets.row(m0 + e) << image(h.tets(e, 0)), image(h.tets(e, 2)), image(h.tets(e, 1)), image(h.tets(e, 3));
  m.tris.resize(2 * k0, 3);
  m.tris.topRows(k0) = h.tris;
  for (Eigen::Index k = 0; k < k0; ++k)
    m.tris.row(k0 + k) << image(h.tris(k, 0)), image(h.tris(k, 2)), image(h.tris(k, 1));
  m.tet_region = Eigen::VectorXi::Zero(2 * m0);
  m.region_names = h.region_names;
  m.tri_surface = Eigen::VectorXi::Zero(2 * k0);
  m.surface_names = h.surface_names;
  t.s.fiber.resize(2 * m0, 3);
  t.s.fiber << t.half.s.fiber, t.half.s.fiber;
  t.s.fiber_kind = Eigen::VectorXi::Ones(2 * m0);
  t.s.activation_plane = Eigen::VectorXi::Zero(2 * m0);
  return t;
}

/// Mean distance of the inner ring of layer iz from the ring's own centroid (the coupled tube
/// is free to drift).
double ring_radius(const SymmetricTube& t, const geom::Points3& x, int iz) {
  const int nt = t.half.nt;
  Eigen::RowVector2d c = Eigen::RowVector2d::Zero();
  for (int it = 0; it < nt; ++it) c += x.row(t.node(0, it, iz)).head<2>();
  c /= nt;
  double s = 0;
  for (int it = 0; it < nt; ++it) s += (x.row(t.node(0, it, iz)).head<2>() - c).norm();
  return s / nt;
}

/// Static constraints of the free tube: z of the mid-section (zero by the mirror symmetry), y
/// of its nodes at theta = 0 and 180 deg and x at 90 and 270 deg (zero by symmetry of the
/// radial answer): removes the six rigid motions and nothing of the deformation.
std::vector<char> rigid_motion_constraints(const SymmetricTube& t) {
  const int nr = t.half.nr, nt = t.half.nt;
  std::vector<char> fixed(static_cast<std::size_t>(3 * t.s.mesh.nodes.rows()), 0);
  for (int it = 0; it < nt; ++it)
    for (int ir = 0; ir <= nr; ++ir) {
      const auto i = static_cast<std::size_t>(t.node(ir, it, 0));
      fixed[3 * i + 2] = 1;
      if (it == 0 || it == nt / 2) fixed[3 * i + 1] = 1;
      if (it == nt / 4 || it == 3 * nt / 4) fixed[3 * i + 0] = 1;
    }
  return fixed;
}

FlowParameters centred_box(int nxy, int nz, double h, double mu) {
  FlowParameters p = test::periodic_box(nxy, nxy, nz, h);
  p.grid.lower = {-0.5 * nxy * h, -0.5 * nxy * h, -0.5 * nz * h};
  p.fluids[0] = p.fluids[1] = FluidProperties{1000.0, mu};
  p.poisson_tolerance = 1e-8;
  return p;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Interaction points: n_e = ceil(point_density L_e / (2 h)) from the longest edge, which in
/// these Kuhn tets is the hex diagonal (~2.3 mm), while their volume is only ~0.23 mm^3.
/// point_density 1 gives one point per tet, 8 per grid cell (h/2 apart: the spacing the
/// default 2 aims at); the default would give n_e = 2, 64 per cell, at 4x the step cost.
IBFEOptions coupling_options() {
  IBFEOptions o;
  o.point_density = 1;
  return o;
}

constexpr double kA = 4e-3, kB = 7e-3, kC = 400, kKappa = 10 * kC, kH = 1.25e-3, kMu = 0.1;

}  // namespace

TEST(IBFETube, DilationUnderInnerTractionMatchesTheStaticSolve) {
  const auto t0 = std::chrono::steady_clock::now();
  const double p = 40;  // [Pa]
  const SymmetricTube t = make_symmetric_tube(kA, kB, 0.01, 3, 24, 5);
  const geom::TetMesh& m = t.s.mesh;
  const geom::Points3 no_fiber = geom::Points3::Zero(m.tets.rows(), 3);
  const std::vector<ElementMaterial> mats(m.tets.rows(), ElementMaterial{kC, 0.0, kKappa, false});
  const PressureLoad load = pressure_on_surface(m, "cavity", p);

  ElasticModel static_model(m.nodes, m.tets, no_fiber, mats);
  geom::Points3 xs = m.nodes;
  StaticOptions opt;
  opt.load_steps = 2;
  const StaticReport srep = solve_static(static_model, rigid_motion_constraints(t), &load, xs, opt);
  ASSERT_TRUE(srep.converged) << "residual " << srep.residual;
  const double a_static = ring_radius(t, xs, 0), end_static = ring_radius(t, xs, 5);

  FlowSolver fluid(centred_box(16, 16, kH, kMu));  // 20 mm box: 5 mm between periodic images
  ElasticModel model(m.nodes, m.tets, no_fiber, mats);
  IBFECoupling ib(fluid, model, coupling_options());
  ib.set_pressure_load(&load);
  const double dt = std::min(fluid.compute_dt(1e9).first, 0.8 * ib.structure_dt(1000));
  const int steps = 800, window = 50;
  double a_before = 0, min_J = 1;
  Eigen::Index points = 0;
  for (int n = 1; n <= steps; ++n) {
    const IBFEStepReport rep = ib.step(dt);
    ASSERT_EQ(rep.inverted, 0) << "step " << n;
    min_J = std::min(min_J, rep.min_J);
    points = rep.interaction_points;
    if (n == steps - window) a_before = ring_radius(t, ib.positions(), 0);
  }
  const double a_fsi = ring_radius(t, ib.positions(), 0), end_fsi = ring_radius(t, ib.positions(), 5);
  const double error = std::abs(a_fsi - a_static) / (a_static - kA);
  const double drift = std::abs(a_fsi - a_before) / (a_fsi - kA);
  const double shift_z = ib.positions().col(2).mean();
  RecordProperty("dt_s", test::sci(dt));
  RecordProperty("steps", steps);
  RecordProperty("interaction_points", static_cast<int>(points));
  RecordProperty("static_newton_iterations", srep.newton_iterations);
  RecordProperty("mid_inner_radius_static_over_A", test::sci(a_static / kA));
  RecordProperty("mid_inner_radius_fsi_over_A", test::sci(a_fsi / kA));
  RecordProperty("mid_displacement_error", test::sci(error));
  RecordProperty("mid_displacement_change_last_50_steps", test::sci(drift));
  RecordProperty("end_inner_radius_static_over_A", test::sci(end_static / kA));
  RecordProperty("end_inner_radius_fsi_over_A", test::sci(end_fsi / kA));
  RecordProperty("min_J", test::sci(min_J));
  RecordProperty("mean_z_shift_m", test::sci(shift_z));
  RecordProperty("wall_s", test::sci(seconds_since(t0)));
  EXPECT_GT(a_static / kA, 1.05);  // clearly measurable dilation
  EXPECT_LT(error, 0.03);
  // Steady: the last 50 steps (23 ms, half the dilation's rise time) move it by under 1%.
  EXPECT_LT(drift, 0.01);
  // The symmetric load has no net force: the tube stays where it is (a Kuhn-split tube that is
  // not mirrored drifts, its lumen rims dilate differently).
  EXPECT_LT(std::abs(shift_z), 1e-3 * kH);
}

TEST(IBFETube, ActivatedBandNarrowsTheLumenOnlyThere) {
  const auto t0 = std::chrono::steady_clock::now();
  const double lambda_band = 0.7, half_band = 2e-3;
  const int nz_half = 12, far = 9;  // 1 mm layers; the far rings at z = +-9 mm, 7 mm past the band
  const SymmetricTube t = make_symmetric_tube(kA, kB, 0.024, 3, 24, nz_half);
  const geom::TetMesh& m = t.s.mesh;
  const geom::Points3 c = test::centroids(m);
  Eigen::VectorXd lambda = Eigen::VectorXd::Ones(m.tets.rows());
  for (Eigen::Index e = 0; e < c.rows(); ++e)
    if (std::abs(c(e, 2)) < half_band) lambda(e) = lambda_band;
  const std::vector<ElementMaterial> mats(m.tets.rows(), ElementMaterial{kC, 4000, kKappa, false});
  struct Measures {
    double narrowing, far_change, s_min, s_mean, s_max, min_J;
  };
  auto measure = [&](const ElasticModel& model, const geom::Points3& x) {
    Eigen::VectorXd J, s;
    model.element_measures(x, J, s);
    Measures r{1 - ring_radius(t, x, 0) / kA, 0, 1e9, 0, 0, J.minCoeff()};
    r.far_change = std::max(std::abs(1 - ring_radius(t, x, far) / kA), std::abs(1 - ring_radius(t, x, -far) / kA));
    int band = 0;
    for (Eigen::Index e = 0; e < c.rows(); ++e)
      if (lambda(e) < 1) {
        r.s_min = std::min(r.s_min, s(e));
        r.s_max = std::max(r.s_max, s(e));
        r.s_mean += s(e);
        ++band;
      }
    r.s_mean /= band;
    return r;
  };

  ElasticModel static_model(m.nodes, m.tets, t.s.fiber, mats);
  static_model.set_fiber_rest_lengths(lambda);
  geom::Points3 xs = m.nodes;
  StaticOptions opt;
  opt.load_steps = 3;
  const StaticReport srep = solve_static(static_model, rigid_motion_constraints(t), nullptr, xs, opt);
  ASSERT_TRUE(srep.converged) << "residual " << srep.residual;
  const Measures st = measure(static_model, xs);

  FlowSolver fluid(centred_box(16, 28, kH, kMu));  // 35 mm long: 11 mm between the tube's images
  ElasticModel model(m.nodes, m.tets, t.s.fiber, mats);
  model.set_fiber_rest_lengths(lambda);
  IBFECoupling ib(fluid, model, coupling_options());
  const double dt = std::min(fluid.compute_dt(1e9).first, 0.8 * ib.structure_dt(1000));
  const int steps = 400, window = 40;
  double narrowing_before = 0, min_J = 1;
  Eigen::Index points = 0;
  for (int n = 1; n <= steps; ++n) {
    const IBFEStepReport rep = ib.step(dt);
    ASSERT_EQ(rep.inverted, 0) << "step " << n;
    min_J = std::min(min_J, rep.min_J);
    points = rep.interaction_points;
    if (n == steps - window) narrowing_before = 1 - ring_radius(t, ib.positions(), 0) / kA;
  }
  const Measures fsi = measure(model, ib.positions());
  const double drift = std::abs(fsi.narrowing - narrowing_before) / fsi.narrowing;
  RecordProperty("dt_s", test::sci(dt));
  RecordProperty("steps", steps);
  RecordProperty("interaction_points", static_cast<int>(points));
  RecordProperty("static_newton_iterations", srep.newton_iterations);
  RecordProperty("band_narrowing_fsi", test::sci(fsi.narrowing));
  RecordProperty("band_narrowing_static", test::sci(st.narrowing));
  RecordProperty("band_narrowing_change_last_40_steps", test::sci(drift));
  RecordProperty("far_radius_change_fsi", test::sci(fsi.far_change));
  RecordProperty("far_radius_change_static", test::sci(st.far_change));
  RecordProperty("band_fiber_stretch_min_fsi", test::sci(fsi.s_min));
  RecordProperty("band_fiber_stretch_mean_fsi", test::sci(fsi.s_mean));
  RecordProperty("band_fiber_stretch_max_fsi", test::sci(fsi.s_max));
  RecordProperty("band_fiber_stretch_min_static", test::sci(st.s_min));
  RecordProperty("band_fiber_stretch_mean_static", test::sci(st.s_mean));
  RecordProperty("band_fiber_stretch_max_static", test::sci(st.s_max));
  RecordProperty("min_J", test::sci(min_J));
  RecordProperty("min_J_static", test::sci(st.min_J));
  RecordProperty("wall_s", test::sci(seconds_since(t0)));
  EXPECT_GT(fsi.narrowing, 0.2);
  // Steady: the last 40 steps (11 ms) change the narrowing by under 1%.
  EXPECT_LT(drift, 0.01);
  // The coupled and static states differ by the fluid's grid-scale pressure on the wall and the
  // volume creep, which test 1 bounds at ~2% of its 8% strain; 5% here for 4x larger strains.
  EXPECT_NEAR(fsi.narrowing, st.narrowing, 0.05 * st.narrowing);
  // Shell theory: the band's bending disturbance decays like exp(-x / l), l = sqrt(R t) /
  // (3 (1 - nu^2))^(1/4) ~ 3 mm for R = 5.5 mm, t = 3 mm: ~0.1 at 7 mm from the band's edge.
  EXPECT_LT(fsi.far_change, 0.1 * fsi.narrowing);
  // Fiber stretch: the band's fibers shorten toward lambda, held back by the matrix (mean and
  // largest between lambda and 1). The thick wall's inner fibers (B / A = 1.75) follow a lumen
  // narrowed by a third and end up slightly below lambda, as in the static solve.
  EXPECT_GT(fsi.s_mean, lambda_band);
  EXPECT_LT(fsi.s_mean, 1.0);
  EXPECT_LT(fsi.s_max, 1.0);
  EXPECT_NEAR(fsi.s_mean, st.s_mean, 0.01);
  EXPECT_NEAR(fsi.s_min, st.s_min, 0.03);  // one inner-wall element: looser
}
