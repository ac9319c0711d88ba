// Constitutive law and discrete forces: nodal forces are minus the
// gradient of the discrete energy (central differences), the tangent is the derivative of the
// forces, the reference state with lambda = 1 is force free, energy is invariant and forces
// are covariant under a rigid rotation; the fiber .vtu and material files are validated.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <random>

#include "libgeom/io/vtu_io.hpp"
#include "libsolver/structure/elastic_model.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

/// A small tube, deformed smoothly (stretch, twist, bulge) plus a random perturbation, with
/// varied rest lengths and some matrix-only cells.
struct Deformed {
  test::Tube tube = test::make_tube(0.01, 0.013, 0.02, 2, 8, 3);
  std::vector<ElementMaterial> materials;
  geom::Points3 x;
  Eigen::VectorXd lambda;
};

Deformed deformed_tube(bool tension_only) {
  Deformed d;
  const auto& m = d.tube.s.mesh;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  d.materials.resize(static_cast<std::size_t>(m.tets.rows()));
  d.lambda.resize(m.tets.rows());
  for (Eigen::Index e = 0; e < m.tets.rows(); ++e) {
    const bool fibered = e % 5 != 0;
    d.materials[e] = ElementMaterial{400, fibered ? 4000.0 : 0.0, 40000, tension_only};
    if (!fibered) d.tube.s.fiber.row(e).setZero();
    // Tension-only: rest lengths around the current fiber stretch, so some fibers are slack.
    d.lambda(e) = (tension_only ? 1.0 : 0.8) + 0.15 * u(rng);
  }
  d.x = m.nodes;
  for (Eigen::Index i = 0; i < m.nodes.rows(); ++i) {
    const Eigen::Vector3d X = m.nodes.row(i).transpose();
    const double twist = 3 * X.z(), bulge = 1 + 0.15 * std::sin(100 * X.z());
    Eigen::Vector3d y(bulge * (std::cos(twist) * X.x() - std::sin(twist) * X.y()),
                      bulge * (std::sin(twist) * X.x() + std::cos(twist) * X.y()), 1.1 * X.z());
    for (int c = 0; c < 3; ++c) y(c) += 2e-4 * u(rng);
    d.x.row(i) = y.transpose();
  }
  return d;
}

}  // namespace

TEST(Material, StressIsTheDerivativeOfTheEnergyDensity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (bool tension_only : {false, true})
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
      for (int i = 0; i < 9; ++i) F(i / 3, i % 3) += 0.3 * u(rng);
      ASSERT_GT(F.determinant(), 0);
      const Eigen::Vector3d a = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const double lambda = 0.7 + 0.3 * (trial % 4) / 3.0;
      const ElementMaterial mat{400, 4000, 40000, tension_only};
      const Eigen::Matrix3d P = first_piola_kirchhoff(F, a, lambda, mat);
      const Eigen::Matrix<double, 9, 9> A = first_piola_kirchhoff_tangent(F, a, lambda, mat);
      const double eps = 1e-6;
      for (int k = 0; k < 9; ++k) {
        Eigen::Matrix3d Fp = F, Fm = F;
        Fp(k / 3, k % 3) += eps;
        Fm(k / 3, k % 3) -= eps;
        const double dpsi =
            (strain_energy_density(Fp, a, lambda, mat) - strain_energy_density(Fm, a, lambda, mat)) / (2 * eps);
        EXPECT_NEAR(dpsi, P(k / 3, k % 3), 1e-6 * P.norm()) << "component " << k;
        const Eigen::Matrix3d dP =
            (first_piola_kirchhoff(Fp, a, lambda, mat) - first_piola_kirchhoff(Fm, a, lambda, mat)) / (2 * eps);
        for (int i = 0; i < 9; ++i) EXPECT_NEAR(dP(i / 3, i % 3), A(i, k), 1e-6 * A.norm());
      }
    }
}

TEST(Material, TensionOnlyFibersAreSlackInCompression) {
  const Eigen::Vector3d a(1, 0, 0);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 0.8;  // fiber stretch 0.8 below rest length 0.9
  const ElementMaterial both{400, 4000, 40000, false}, tension{400, 4000, 40000, true}, matrix{400, 0, 40000, false};
  EXPECT_DOUBLE_EQ(strain_energy_density(F, a, 0.9, tension), strain_energy_density(F, a, 0.9, matrix));
  // Eq. 7 as written: C'/2 (0.8/0.9 - 1)^2 on top of the matrix.
  EXPECT_NEAR(strain_energy_density(F, a, 0.9, both) - strain_energy_density(F, a, 0.9, matrix),
              0.5 * 4000 * std::pow(0.8 / 0.9 - 1, 2), 1e-9);
}

TEST(ElasticModel, ForcesAreMinusTheEnergyGradient) {
  for (bool tension_only : {false, true}) {
    Deformed d = deformed_tube(tension_only);
    ElasticModel model(d.tube.s.mesh.nodes, d.tube.s.mesh.tets, d.tube.s.fiber, d.materials);
    model.set_fiber_rest_lengths(d.lambda);
    geom::Points3 f;
    ASSERT_EQ(model.forces(d.x, f), 0);
    Eigen::VectorXd J, stretch;
    model.element_measures(d.x, J, stretch);
    int slack = 0, taut = 0;
    for (Eigen::Index e = 0; e < stretch.size(); ++e)
      if (d.materials[e].fiber_modulus > 0) (stretch(e) < d.lambda(e) ? slack : taut) += 1;
    if (tension_only) {
      EXPECT_GT(slack, 20);
      EXPECT_GT(taut, 20);
    }
    const double h = 1e-7;  // [m], mesh size ~1e-3 m
    double worst = 0;
    for (Eigen::Index i = 0; i < d.x.rows(); ++i)
      for (int c = 0; c < 3; ++c) {
        geom::Points3 xp = d.x, xm = d.x;
        xp(i, c) += h;
        xm(i, c) -= h;
        const double grad = (model.energy(xp) - model.energy(xm)) / (2 * h);
        worst = std::max(worst, std::abs(grad + f(i, c)));
      }
    const double relative = worst / f.cwiseAbs().maxCoeff();
    RecordProperty(tension_only ? "fd_relative_error_tension_only" : "fd_relative_error", test::sci(relative));
    EXPECT_LT(relative, 1e-6) << "tension_only " << tension_only;
  }
}

TEST(ElasticModel, StiffnessIsTheForceDerivative) {
  Deformed d = deformed_tube(false);
  ElasticModel model(d.tube.s.mesh.nodes, d.tube.s.mesh.tets, d.tube.s.fiber, d.materials);
  model.set_fiber_rest_lengths(d.lambda);
  std::vector<Eigen::Triplet<double>> t;
  model.append_stiffness(d.x, t);
  const Eigen::Index n = d.x.rows();
  Eigen::SparseMatrix<double> K(3 * n, 3 * n);
  K.setFromTriplets(t.begin(), t.end());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  geom::Points3 dir(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) dir.row(i) << u(rng), u(rng), u(rng);
  const double h = 1e-8;
  geom::Points3 fp, fm, xp = d.x + h * dir, xm = d.x - h * dir;
  model.forces(xp, fp);
  model.forces(xm, fm);
  Eigen::VectorXd v(3 * n), fd(3 * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      v(3 * i + c) = dir(i, c);
      fd(3 * i + c) = -(fp(i, c) - fm(i, c)) / (2 * h);
    }
  const Eigen::VectorXd Kv = K * v;
  const double relative = (Kv - fd).norm() / Kv.norm();
  RecordProperty("stiffness_fd_relative_error", test::sci(relative));
  EXPECT_LT(relative, 1e-6);
  const Eigen::SparseMatrix<double> asym = K - Eigen::SparseMatrix<double>(K.transpose());
  EXPECT_LT(asym.norm(), 1e-12 * K.norm());
}

TEST(ElasticModel, ReferenceStateWithUnitRestLengthIsForceFree) {
  Deformed d = deformed_tube(false);
  ElasticModel model(d.tube.s.mesh.nodes, d.tube.s.mesh.tets, d.tube.s.fiber, d.materials);
  // Scale: the forces and energy of a uniform 0.1% stretch.
  geom::Points3 f, f_scale;
  model.forces(1.001 * d.tube.s.mesh.nodes, f_scale);
  const double energy_scale = model.energy(1.001 * d.tube.s.mesh.nodes);
  model.forces(d.tube.s.mesh.nodes, f);
  const double relative = f.cwiseAbs().maxCoeff() / f_scale.cwiseAbs().maxCoeff();
  RecordProperty("reference_force_relative", test::sci(relative));
  EXPECT_LT(relative, 1e-10);
  EXPECT_LT(std::abs(model.energy(d.tube.s.mesh.nodes)), 1e-10 * energy_scale);
  // With lambda < 1 the reference state is not in equilibrium: activation does drive motion.
  model.set_fiber_rest_lengths(Eigen::VectorXd::Constant(model.element_count(), 0.8));
  model.forces(d.tube.s.mesh.nodes, f);
  EXPECT_GT(f.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ElasticModel, RigidRotationLeavesEnergyAndRotatesForces) {
  Deformed d = deformed_tube(false);
  ElasticModel model(d.tube.s.mesh.nodes, d.tube.s.mesh.tets, d.tube.s.fiber, d.materials);
  model.set_fiber_rest_lengths(d.lambda);
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::RowVector3d shift(0.3, -0.2, 0.05);
  const geom::Points3 xr = (d.x * Q.transpose()).rowwise() + shift;
  geom::Points3 f, fr;
  model.forces(d.x, f);
  model.forces(xr, fr);
  const double e = model.energy(d.x), er = model.energy(xr);
  EXPECT_NEAR(er, e, 1e-12 * e);
  const double relative = (fr - f * Q.transpose()).cwiseAbs().maxCoeff() / f.cwiseAbs().maxCoeff();
  RecordProperty("rotation_force_relative_error", test::sci(relative));
  EXPECT_LT(relative, 1e-10);
  // Internal forces balance: zero net force and zero net torque.
  EXPECT_LT(f.colwise().sum().norm(), 1e-12 * f.cwiseAbs().sum());
}

namespace {

std::string write_fiber_vtu(const test::Tube& t, const std::string& name,
                            const std::function<void(geom::CellFields&)>& edit) {
  geom::CellFields fields;
  fields.ints.emplace_back("fiber_kind", t.s.fiber_kind);
  fields.ints.emplace_back("activation_plane", t.s.activation_plane);
  fields.reals.emplace_back("fiber", Eigen::MatrixXd(t.s.fiber));
  fields.reals.emplace_back("plane_distance", Eigen::MatrixXd::Zero(t.s.fiber.rows(), 1));
  fields.reals.emplace_back("arc_length", Eigen::MatrixXd::Zero(t.s.fiber.rows(), 1));
  edit(fields);
  const auto dir = std::filesystem::temp_directory_path() / "gisim_structure_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  geom::write_vtu(path, t.s.mesh, fields);
  return path;
}

void expect_error(const std::string& path, const std::string& field) {
  try {
    read_structure_vtu(path);
    ADD_FAILURE() << "no error for " << field;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("field '" + field), std::string::npos) << what;
  }
}

}  // namespace

TEST(StructureMesh, ReadsTheFiberVtuAndRejectsBadFields) {
  test::Tube t = test::make_tube(0.01, 0.013, 0.02, 1, 6, 2);
  t.s.activation_plane.setConstant(4);
  const StructureMesh s = read_structure_vtu(write_fiber_vtu(t, "ok.vtu", [](geom::CellFields&) {}));
  ASSERT_EQ(s.mesh.tets.rows(), t.s.mesh.tets.rows());
  EXPECT_LT((s.fiber - t.s.fiber).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(s.activation_plane.maxCoeff(), 4);
  EXPECT_EQ(s.mesh.region_names.at(0), "CM");

  expect_error(write_fiber_vtu(t, "nofiber.vtu", [](geom::CellFields& f) { f.reals.clear(); }), "fiber");
  expect_error(write_fiber_vtu(t, "kind.vtu", [](geom::CellFields& f) { f.ints[0].second(3) = 5; }), "fiber_kind");
  expect_error(write_fiber_vtu(t, "plane.vtu", [](geom::CellFields& f) { f.ints[1].second(2) = -1; }),
               "activation_plane");
  expect_error(write_fiber_vtu(t, "unit.vtu", [](geom::CellFields& f) { f.reals[0].second.row(1) *= 1.01; }), "fiber");
  expect_error(write_fiber_vtu(t, "zero.vtu", [](geom::CellFields& f) { f.ints[0].second(1) = 0; }), "fiber");
  expect_error(write_fiber_vtu(t, "nan.vtu", [](geom::CellFields& f) { f.reals[0].second(0, 1) = std::nan(""); }),
               "fiber");
}

TEST(MaterialTable, ParsesLayersAndRejectsUnknownKeys) {
  auto parse = [](const char* text) {
    const nlohmann::json j = nlohmann::json::parse(text);
    return parse_material_table(core::JsonReader(j, "m.json"));
  };
  const auto table = parse(R"({"default": {"bulk_modulus": 1e5},
      "layers": {"LM": {"fiber_modulus": 2000, "fiber_tension_only": true}}})");
  EXPECT_DOUBLE_EQ(table.of("CM").matrix_modulus, 400);
  EXPECT_DOUBLE_EQ(table.of("CM").bulk_modulus, 1e5);
  EXPECT_DOUBLE_EQ(table.of("LM").fiber_modulus, 2000);
  EXPECT_DOUBLE_EQ(table.of("LM").bulk_modulus, 1e5);
  EXPECT_TRUE(table.of("LM").fiber_tension_only);
  EXPECT_THROW(parse(R"({"layers": {"CM": {"C": 1}}})"), core::InputError);
  EXPECT_THROW(parse(R"({"default": {"matrix_modulus": -1}})"), core::InputError);
  const auto shipped = load_material_table(std::string(GISIM_DATA_DIR) + "/materials.json");
  EXPECT_DOUBLE_EQ(shipped.of("CM").matrix_modulus, 400);
  EXPECT_DOUBLE_EQ(shipped.of("LM").fiber_modulus, 4000);
}
