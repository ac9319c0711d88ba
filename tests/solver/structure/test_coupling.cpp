// Eulerian-Lagrangian coupling operators: kernel moment conditions,
// spreading and interpolation adjoint to round-off, uniform and linear velocities interpolated
// exactly, total force conserved by spreading, interaction-point rules exact for linear
// functions and dense enough, L2 projection exact for linear fields.
#include <gtest/gtest.h>

#include <omp.h>

#include <random>

#include "libsolver/coupling/delta_kernel.hpp"
#include "libsolver/coupling/interaction_points.hpp"
#include "libsolver/coupling/l2_projection.hpp"
#include "libsolver/coupling/mac_interaction.hpp"
#include "libsolver/structure/elastic_model.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

const DeltaKernel kKernels[] = {DeltaKernel::IB_4, DeltaKernel::IB_3, DeltaKernel::BSPLINE_3};

Grid small_grid() {
  Grid g;
  g.n = {20, 18, 22};
  g.h = 1e-3;
  g.lower = {-0.01, -0.009, -0.001};
  return g;
}

/// Random points well inside the grid (at least 3 cells from the valid box).
geom::Points3 random_points(const Grid& g, int count, std::mt19937& rng) {
  geom::Points3 X(count, 3);
  for (int d = 0; d < 3; ++d) {
    std::uniform_real_distribution<double> u(g.lower[d] + 3 * g.h, g.lower[d] + (g.n[d] - 3) * g.h);
    for (int q = 0; q < count; ++q) X(q, d) = u(rng);
  }
  return X;
}

}  // namespace

TEST(DeltaKernel, MomentConditions) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  for (DeltaKernel k : kKernels) {
    for (int trial = 0; trial < 200; ++trial) {
      const double s = u(rng);
      std::array<double, kMaxKernelWidth> w;
      const int i0 = kernel_stencil(k, s, w);
      double m0 = 0, m1 = 0, m2 = 0, sq = 0, even = 0;
      for (int m = 0; m < kernel_width(k); ++m) {
        const double r = s - (i0 + m);
        m0 += w[m], m1 += r * w[m], m2 += r * r * w[m], sq += w[m] * w[m];
        if ((i0 + m) % 2 == 0) even += w[m];
        EXPECT_GE(w[m], 0);
      }
      // The stencil covers the whole support: the next points outside it have zero weight.
      EXPECT_EQ(kernel_value(k, s - (i0 - 1)), 0.0);
      EXPECT_EQ(kernel_value(k, s - (i0 + kernel_width(k))), 0.0);
      EXPECT_NEAR(m0, 1, 1e-14) << to_string(k);
      EXPECT_NEAR(m1, 0, 1e-14) << to_string(k);
      if (k == DeltaKernel::IB_4) {
        EXPECT_NEAR(sq, 3.0 / 8, 1e-14);
        EXPECT_NEAR(even, 0.5, 1e-14);
      } else if (k == DeltaKernel::IB_3) {
        EXPECT_NEAR(sq, 0.5, 1e-14);
      } else {
        EXPECT_NEAR(m2, 0.25, 1e-14);
      }
    }
    EXPECT_EQ(parse_delta_kernel(to_string(k)), k);
  }
  EXPECT_THROW(parse_delta_kernel("IB_5"), std::invalid_argument);
}

TEST(MacInteraction, SpreadAndInterpolateAreAdjoint) {
  const Grid g = small_grid();
  std::mt19937 rng(2);
  std::normal_distribution<double> n01;
  const geom::Points3 X = random_points(g, 500, rng);
  geom::Points3 F(X.rows(), 3);
  for (Eigen::Index q = 0; q < F.rows(); ++q) F.row(q) << n01(rng), n01(rng), n01(rng);
  FaceField u;
  u.resize(g);
  for (auto& c : u.c)
    for (double& v : c) v = n01(rng);
  for (DeltaKernel k : kKernels) {
    MacInteraction ib(g, k);
    FaceField f;
    f.resize(g);
    ib.spread(X, F, f);
    geom::Points3 U;
    ib.interpolate(u, X, U);
    double grid_side = 0, magnitude = 0;
    for (int c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < g.size(); ++i) {
        grid_side += g.cell_volume() * f.c[c][i] * u.c[c][i];
        magnitude += g.cell_volume() * std::abs(f.c[c][i] * u.c[c][i]);
      }
    const double point_side = (F.array() * U.array()).sum();
    const double relative = std::abs(grid_side - point_side) / magnitude;
    RecordProperty("adjoint_relative_" + to_string(k), test::sci(relative));
    EXPECT_LT(relative, 1e-13) << to_string(k);
  }
}

TEST(MacInteraction, InterpolatesLinearVelocityExactlyAndConservesForce) {
  const Grid g = small_grid();
  std::mt19937 rng(4);
  const geom::Points3 X = random_points(g, 300, rng);
  // u_c = b_c + sum_d A_cd x_d on every stored face: a uniform field is the case A = 0.
  Eigen::Matrix3d A;
  A << 0.3, -1.2, 0.5, 2.0, 0.1, -0.7, -0.4, 0.9, 1.5;
  const Eigen::Vector3d b(0.02, -0.05, 0.01);
  for (bool uniform : {true, false}) {
    FaceField u;
    u.resize(g);
    for (int c = 0; c < 3; ++c)
      for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
        for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
          for (int i = -kGhost; i <= g.n[0] + kGhost; ++i) {
            const auto x = g.position(i, j, k, c);
            u.c[c][g.index(i, j, k)] = b(c) + (uniform ? 0.0 : A(c, 0) * x[0] + A(c, 1) * x[1] + A(c, 2) * x[2]);
          }
    for (DeltaKernel k : kKernels) {
      MacInteraction ib(g, k);
      geom::Points3 U;
      ib.interpolate(u, X, U);
      double worst = 0;
      for (Eigen::Index q = 0; q < X.rows(); ++q)
        worst = std::max(worst, (U.row(q).transpose() - b -
                                 (uniform ? Eigen::Vector3d::Zero() : Eigen::Vector3d(A * X.row(q).transpose())))
                                    .cwiseAbs()
                                    .maxCoeff());
      EXPECT_LT(worst, 1e-15) << to_string(k) << (uniform ? " uniform" : " linear");
    }
  }
  std::normal_distribution<double> n01;
  geom::Points3 F(X.rows(), 3);
  for (Eigen::Index q = 0; q < F.rows(); ++q) F.row(q) << n01(rng), n01(rng), n01(rng);
  const Eigen::RowVector3d total = F.colwise().sum();
  for (DeltaKernel k : kKernels) {
    MacInteraction ib(g, k);
    FaceField f;
    f.resize(g);
    ib.spread(X, F, f);
    Eigen::RowVector3d spread_total = Eigen::RowVector3d::Zero();
    for (int c = 0; c < 3; ++c)
      for (double v : f.c[c]) spread_total(c) += v * g.cell_volume();
    EXPECT_LT((spread_total - total).norm(), 1e-13 * F.cwiseAbs().sum()) << to_string(k);
  }
}

TEST(MacInteraction, SpreadingDoesNotDependOnTheThreadCount) {
  Grid g = small_grid();
  g.n = {16, 60, 16};
  std::mt19937 rng(5);
  const geom::Points3 X = random_points(g, 20000, rng);
  std::normal_distribution<double> n01;
  geom::Points3 F(X.rows(), 3);
  for (Eigen::Index q = 0; q < F.rows(); ++q) F.row(q) << n01(rng), n01(rng), n01(rng);
  MacInteraction ib(g, DeltaKernel::IB_4);
  FaceField one, two;
  one.resize(g);
  two.resize(g);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  ib.spread(X, F, one);
  omp_set_num_threads(2);
  ib.spread(X, F, two);
  omp_set_num_threads(threads);
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(one.c[c] == two.c[c]) << "component " << c;
}

TEST(MacInteraction, PeriodicFoldKeepsAdjointnessAndTotalForceOnTheUnknowns) {
  const Grid g = small_grid();
  Boundaries bc;
  for (int d = 0; d < 3; ++d)
    for (auto& s : bc.side[d]) s.kind = d == 1 ? BoundaryKind::NoSlip : BoundaryKind::Periodic;
  // Points across the periodic x and z boundaries (stencils reach ghosts), inside along y.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> ux(g.lower[0] - 1.5 * g.h, g.lower[0] + 1.5 * g.h),
      uy(g.lower[1] + 3 * g.h, g.lower[1] + (g.n[1] - 3) * g.h),
      uz(g.lower[2] + (g.n[2] - 1.5) * g.h, g.lower[2] + (g.n[2] + 1.5) * g.h);
  std::normal_distribution<double> n01;
  geom::Points3 X(400, 3), F(400, 3);
  for (Eigen::Index q = 0; q < X.rows(); ++q) {
    X.row(q) << ux(rng), uy(rng), uz(rng);
    F.row(q) << n01(rng), n01(rng), n01(rng);
  }
  FaceField u;
  u.resize(g);
  for (auto& c : u.c)
    for (double& v : c) v = n01(rng);
  fill_velocity_ghosts(g, bc, u);  // the flow core's wrap and wall fill
  for (DeltaKernel k : kKernels) {
    MacInteraction ib(g, k);
    FaceField f;
    f.resize(g);
    ib.spread(X, F, f);
    fold_periodic_ghosts(g, bc, f);
    geom::Points3 U;
    ib.interpolate(u, X, U);
    double grid_side = 0, magnitude = 0;
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) {
      const auto range = face_unknown_range(g, bc, c);
      for (int kk = 0; kk < g.n[2]; ++kk)
        for (int j = 0; j < g.n[1] + (c == 1 ? 1 : 0); ++j)
          for (int i = 0; i < g.n[0]; ++i) {
            if (c == 1 && (j < range[0] || j >= range[1])) continue;
            const std::ptrdiff_t idx = g.index(i, j, kk);
            grid_side += g.cell_volume() * f.c[c][idx] * u.c[c][idx];
            magnitude += g.cell_volume() * std::abs(f.c[c][idx] * u.c[c][idx]);
            total(c) += g.cell_volume() * f.c[c][idx];
          }
    }
    const double point_side = (F.array() * U.array()).sum();
    EXPECT_LT(std::abs(grid_side - point_side), 1e-13 * magnitude) << to_string(k);
    EXPECT_LT((total - F.colwise().sum().transpose()).norm(), 1e-13 * F.cwiseAbs().sum()) << to_string(k);
  }
}

TEST(MacInteraction, RejectsPointsWhoseStencilLeavesTheGrid) {
  const Grid g = small_grid();
  MacInteraction ib(g, DeltaKernel::IB_4);
  geom::Points3 X(1, 3);
  X << g.lower[0] - 2.5 * g.h, 0, 0.005;
  FaceField u;
  u.resize(g);
  geom::Points3 U;
  EXPECT_THROW(ib.interpolate(u, X, U), std::runtime_error);
  X(0, 0) = g.lower[0] - 0.5 * g.h;  // stencil reaches index -2 or -3: still stored
  EXPECT_NO_THROW(ib.interpolate(u, X, U));
}

TEST(InteractionPoints, LatticeRuleIsExactForLinearFunctions) {
  for (int n = 1; n <= 6; ++n) {
    const auto bary = InteractionPoints::lattice(n);
    ASSERT_EQ(bary.rows(), n * n * n);
    for (Eigen::Index l = 0; l < bary.rows(); ++l) {
      EXPECT_NEAR(bary.row(l).sum(), 1, 1e-15);
      EXPECT_GT(bary.row(l).minCoeff(), 0);
    }
    // Equal weights integrate each barycentric coordinate (each hat function) to 1/4.
    const Eigen::RowVector4d mean = bary.colwise().mean();
    EXPECT_LT((mean - Eigen::RowVector4d::Constant(0.25)).cwiseAbs().maxCoeff(), 1e-14) << "n = " << n;
  }
}

TEST(InteractionPoints, DensityFollowsTheDeformedSizeAndCoversEveryElement) {
  const test::Tube t = test::make_tube(0.01, 0.013, 0.02, 2, 12, 4);
  ElasticModel model(t.s.mesh.nodes, t.s.mesh.tets, t.s.fiber, std::vector<ElementMaterial>(t.s.mesh.tets.rows()));
  InteractionPoints pts(t.s.mesh.tets, t.s.mesh.nodes.rows(), model.reference_volumes());
  const double h = 1.5e-3;
  for (double stretch : {1.0, 1.8}) {
    const geom::Points3 x = stretch * t.s.mesh.nodes;
    pts.update(x, h);
    EXPECT_NEAR(pts.weights().sum(), model.reference_volumes().sum(), 1e-15);
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(0, 1);
    double worst_gap = 0, worst_spacing = 0;
    int largest_order = 0;
    for (Eigen::Index e = 0; e < t.s.mesh.tets.rows(); e += 7) {
      double longest = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          longest = std::max(longest, (x.row(t.s.mesh.tets(e, a)) - x.row(t.s.mesh.tets(e, b))).norm());
      EXPECT_EQ(pts.subdivision(e), std::max(1, static_cast<int>(std::ceil(longest / h))));
      largest_order = std::max(largest_order, pts.subdivision(e));
      // Mean spacing of the element's points: (V / n^3)^(1/3) <= h / 2 (point_density 2).
      double volume = 0;
      for (Eigen::Index q = pts.element_offsets()[e]; q < pts.element_offsets()[e + 1]; ++q) volume += pts.weights()(q);
      volume *= std::pow(stretch, 3);
      const int n = pts.subdivision(e);
      worst_spacing = std::max(worst_spacing, std::cbrt(volume / (n * n * n)));
      // Sample the element: distance of material points to the nearest interaction point.
      for (int sample = 0; sample < 50; ++sample) {
        Eigen::Vector4d w(-std::log(u(rng)), -std::log(u(rng)), -std::log(u(rng)), -std::log(u(rng)));
        w /= w.sum();
        Eigen::RowVector3d p = Eigen::RowVector3d::Zero();
        for (int a = 0; a < 4; ++a) p += w(a) * x.row(t.s.mesh.tets(e, a));
        double nearest = 1e9;
        for (Eigen::Index q = pts.element_offsets()[e]; q < pts.element_offsets()[e + 1]; ++q)
          nearest = std::min(nearest, (pts.positions().row(q) - p).norm());
        worst_gap = std::max(worst_gap, nearest);
      }
    }
    RecordProperty("max_gap_over_h_stretch_" + std::to_string(static_cast<int>(10 * stretch)),
                   test::sci(worst_gap / h));
    RecordProperty("max_mean_spacing_over_h_stretch_" + std::to_string(static_cast<int>(10 * stretch)),
                   test::sci(worst_spacing / h));
    EXPECT_LE(worst_spacing, 0.5 * h) << "stretch " << stretch;
    EXPECT_LT(worst_gap, 0.5 * h) << "stretch " << stretch;
    if (stretch > 1) {
      EXPECT_GE(largest_order, 5);
    }
  }
}

TEST(L2Projection, ReproducesUniformFieldsConvergesOnLinearOnesAndConservesForce) {
  const test::Tube t = test::make_tube(0.004, 0.006, 0.01, 2, 12, 5);
  ElasticModel model(t.s.mesh.nodes, t.s.mesh.tets, t.s.fiber, std::vector<ElementMaterial>(t.s.mesh.tets.rows()));
  InteractionPoints pts(t.s.mesh.tets, t.s.mesh.nodes.rows(), model.reference_volumes());
  Grid g;
  g.n = {16, 16, 16};
  g.h = 1e-3;
  g.lower = {-0.008, -0.008, -0.003};
  MacInteraction ib(g, DeltaKernel::IB_4);
  L2Projection consistent(t.s.mesh.tets, t.s.mesh.nodes.rows(), model.reference_volumes(), MassKind::Consistent);
  L2Projection lumped(t.s.mesh.tets, t.s.mesh.nodes.rows(), model.reference_volumes(), MassKind::Lumped);
  // u = b + A x on the grid, interpolated at the points (exactly) and projected onto the nodes.
  Eigen::Matrix3d A;
  A << 0.3, -1.2, 0.5, 2.0, 0.1, -0.7, -0.4, 0.9, 1.5;
  const Eigen::Vector3d b(0.02, -0.05, 0.01);
  auto projection_errors = [&](bool uniform, double density) {
    pts.update(t.s.mesh.nodes, g.h, density);
    FaceField u;
    u.resize(g);
    for (int c = 0; c < 3; ++c)
      for (int k = -kGhost; k <= g.n[2] + kGhost; ++k)
        for (int j = -kGhost; j <= g.n[1] + kGhost; ++j)
          for (int i = -kGhost; i <= g.n[0] + kGhost; ++i) {
            const auto x = g.position(i, j, k, c);
            u.c[c][g.index(i, j, k)] = b(c) + (uniform ? 0.0 : A(c, 0) * x[0] + A(c, 1) * x[1] + A(c, 2) * x[2]);
          }
    geom::Points3 U, rhs, nodal, nodal_lumped;
    ib.interpolate(u, pts.positions(), U);
    pts.weighted_nodal_sums(U, rhs);
    const geom::Points3 exact = uniform ? geom::Points3(b.transpose().replicate(t.s.mesh.nodes.rows(), 1))
                                        : geom::Points3((t.s.mesh.nodes * A.transpose()).rowwise() + b.transpose());
    const double scale = exact.cwiseAbs().maxCoeff();
    consistent.solve(rhs, nodal);
    lumped.solve(rhs, nodal_lumped);
    return std::array<double, 2>{(nodal - exact).cwiseAbs().maxCoeff() / scale,
                                 (nodal_lumped - exact).cwiseAbs().maxCoeff() / scale};
  };
  // Mass inner product of constant fields: the volume times a . b, for both masses.
  const double volume = model.reference_volumes().sum();
  const geom::Points3 ca = Eigen::RowVector3d(1, 2, -1).replicate(t.s.mesh.nodes.rows(), 1),
                      cb = Eigen::RowVector3d(0.5, 0.25, 3).replicate(t.s.mesh.nodes.rows(), 1);
  EXPECT_NEAR(consistent.inner(ca, cb), volume * (0.5 + 0.5 - 3), 1e-12 * volume);
  EXPECT_NEAR(lumped.inner(ca, cb), volume * (0.5 + 0.5 - 3), 1e-12 * volume);
  // Constants: the point rule integrates N_a * const exactly, both projections are exact.
  const auto uniform = projection_errors(true, 2.0);
  EXPECT_LT(uniform[0], 1e-10);
  EXPECT_LT(uniform[1], 1e-12);
  // Linear fields: the rule integrates N_a * u (quadratic) with an O(sub-tet^2) error, so the
  // consistent projection converges at second order in the point spacing; lumping keeps its
  // first-order error in the element size whatever the point density.
  const auto coarse = projection_errors(false, 2.0), fine = projection_errors(false, 4.0);
  RecordProperty("consistent_error_density2", test::sci(coarse[0]));
  RecordProperty("consistent_error_density4", test::sci(fine[0]));
  RecordProperty("lumped_error_density2", test::sci(coarse[1]));
  RecordProperty("lumped_error_density4", test::sci(fine[1]));
  EXPECT_GT(coarse[0] / fine[0], 3.0);
  EXPECT_GT(fine[1], 0.5 * coarse[1]);
  EXPECT_GT(coarse[1], 10 * coarse[0]);

  // Nodal forces G -> density M^-1 G -> point forces -> grid: the total is sum G.
  pts.update(t.s.mesh.nodes, g.h);
  std::mt19937 rng(8);
  std::normal_distribution<double> n01;
  geom::Points3 G(t.s.mesh.nodes.rows(), 3), density, point_forces;
  for (Eigen::Index i = 0; i < G.rows(); ++i) G.row(i) << n01(rng), n01(rng), n01(rng);
  consistent.solve(G, density);
  pts.point_forces_from_density(density, point_forces);
  FaceField f;
  f.resize(g);
  ib.spread(pts.positions(), point_forces, f);
  Eigen::RowVector3d grid_total = Eigen::RowVector3d::Zero();
  for (int c = 0; c < 3; ++c)
    for (double v : f.c[c]) grid_total(c) += v * g.cell_volume();
  const double relative = (grid_total - G.colwise().sum()).norm() / G.cwiseAbs().sum();
  RecordProperty("force_chain_relative_error", test::sci(relative));
  EXPECT_LT(relative, 1e-10);
}
