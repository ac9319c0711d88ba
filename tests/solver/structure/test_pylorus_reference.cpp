// The wall-alone reference of a section's lumen area (static equilibrium without fluid under the
// case's rest lengths), through a case file as gisim report reads it:
//  - a thin tube whose circular fibers get lambda = 0.8 on a band reaching its free end: there
//    the ring is homogeneous and free of axial force, so the area ratio is that of the free
//    thin ring (the stationary point of psi over radial, hoop and axial stretch), and the
//    reference area is the inscribed polygon's to round-off;
//  - a tube with one contracted band: narrower than at rest, not narrower than a uniform ring,
//    equal to the static solve of the whole mesh with the same nodes fixed (the sub-mesh is
//    exact), and nearly independent of how far out the nodes are fixed.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "libfiber/io/fiber_mesh_file.hpp"
#include "libgeom/io/planes_file.hpp"
#include "libsolver/analysis/pylorus_reference.hpp"
#include "libsolver/case/case.hpp"
#include "libsolver/monitor/cavity_monitor.hpp"
#include "libsolver/monitor/section_monitor.hpp"
#include "tube_mesh.hpp"

using namespace gisim;
using namespace gisim::solver;
namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / "gisim_pylorus_reference_test";

/// Writes tube t (activation plane 12 on the elements with band_lo < z < band_hi), planes
/// 1..3 normal to its axis at z = L/4, L/2, 3L/4 and a hold schedule (lambda = 1 - r_max from
/// t = 1 s) into `dir`; returns the case.
Case write_tube_case(const fs::path& dir, test::Tube& t, double band_lo, double band_hi, double r_max) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  const geom::Points3 c = test::centroids(t.s.mesh);
  for (Eigen::Index e = 0; e < c.rows(); ++e) t.s.activation_plane(e) = c(e, 2) > band_lo && c(e, 2) < band_hi ? 12 : 0;
  const Eigen::Index m = t.s.mesh.tets.rows();
  fiber::write_fiber_mesh((dir / "tube.vtu").string(),
                          fiber::FiberMesh{t.s.mesh, t.s.fiber, t.s.fiber_kind, t.s.activation_plane,
                                           Eigen::VectorXd::Zero(m), Eigen::VectorXd::Zero(m)});
  geom::PlanesFile planes;
  planes.model = "stomach";
  const int samples = 41;
  planes.centerline.length = t.L;
  planes.centerline.s = Eigen::VectorXd::LinSpaced(samples, 0, t.L);
  planes.centerline.points = geom::Points3::Zero(samples, 3);
  planes.centerline.points.col(2) = planes.centerline.s;
  planes.centerline.tangents = geom::Points3::Zero(samples, 3);
  planes.centerline.tangents.col(2).setOnes();
  for (int k = 1; k <= 3; ++k) {
    geom::SectionPlane p;
    p.index = k;
    p.name = "plane_" + std::to_string(k);
    p.origin = Eigen::Vector3d(0, 0, k * t.L / 4);
    p.normal = Eigen::Vector3d::UnitZ();
    p.major_axis = Eigen::Vector3d::UnitX();
    p.minor_axis = Eigen::Vector3d::UnitY();
    p.semi_major = p.semi_minor = t.A;
    p.arc_length = k * t.L / 4;
    planes.planes.push_back(p);
  }
  geom::write_planes_file((dir / "planes.json").string(), planes);
  std::ofstream(dir / "activation.json") << R"({"format": "gisim-activation", "version": 1, "planes": [
    {"plane": 12, "law": "hold", "t_a": 0.0, "t_hold": 1.0, "r_max": )"
                                         << r_max << "}]}";
  const nlohmann::json j = nlohmann::json::parse(R"({
    "grid": {"spacing": 0.002, "margin": 0.006},
    "fluids": {"inside": {"density": 1000, "viscosity": 0.01}, "outside": {"density": 1000, "viscosity": 0.01}},
    "gravity": [0, 0, 0],
    "initial": {"shape": {"type": "half_space", "point": [0, 0, 1], "normal": [0, 0, 1]}},
    "time": {"end": 4.0},
    "structure": {"mesh": "tube.vtu", "activation": "activation.json", "sections": "planes.json"}
  })");
  return parse_case(j, (dir / "case.json").string());
}

/// Area of the regular n-gon inscribed in a circle of radius r.
double polygon_area(int n, double r) { return 0.5 * n * r * r * std::sin(2 * M_PI / n); }

/// Equilibrium of a free thin ring with hoop fibers of rest length lambda (no pressure, no
/// axial force): the stationary point of psi(l_r, s, l_z) = C/2 (l_r^2 + s^2 + l_z^2 - 3) - C ln J
/// + kappa/2 (ln J)^2 + C'/2 (s/lambda - 1)^2, J = l_r s l_z, where l_r = l_z = q by symmetry;
/// Newton's method on (q, s). Returns {q, s}.
std::array<double, 2> free_ring_stretches(double C, double Cf, double kappa, double lambda) {
  double q = 1, s = 1;
  for (int it = 0; it < 50; ++it) {
    const double lnJ = std::log(q * q * s);
    const double g1 = C * q - C / q + kappa * lnJ / q;
    const double g2 = C * s - C / s + kappa * lnJ / s + Cf / lambda * (s / lambda - 1);
    const double a11 = C + C / (q * q) + kappa * (2 - lnJ) / (q * q), a12 = kappa / (q * s);
    const double a21 = 2 * kappa / (q * s),
                 a22 = C + C / (s * s) + kappa * (1 - lnJ) / (s * s) + Cf / (lambda * lambda);
    const double det = a11 * a22 - a12 * a21;
    q -= (a22 * g1 - a12 * g2) / det;
    s -= (a11 * g2 - a21 * g1) / det;
  }
  return {q, s};
}

/// Inner radius of that ring for a tube A <= R <= B: mid-surface radius s (A + B)/2, wall
/// q (B - A); the hoop stretch's gradient through the wall changes it at O(((B - A)/A)^2).
double free_ring_inner_radius(double A, double B, double C, double Cf, double kappa, double lambda) {
  const auto [q, s] = free_ring_stretches(C, Cf, kappa, lambda);
  return s * 0.5 * (A + B) - q * 0.5 * (B - A);
}

}  // namespace

TEST(StaticSectionArea, ThinFiberRingMatchesTheFreeRing) {
  // A = 10 mm, wall 0.5 mm, 40 mm long, 32 around, 48 along; the fibers of 0 < z < 20 mm at
  // lambda = 0.8 from t = 1 s; the paper's CM law (C = 400 Pa, C' = 4 kPa, kappa = 40 kPa).
  // Plane 1 at z = 10 mm with 2.5 A free around it: the end z = 0 is free (no axial force, as in
  // the free ring), and the band's edge at z = 20 mm and the fixed nodes beyond z ~ 33 mm are 5
  // and 12 bending lengths sqrt(A (B - A)) / (3 (1 - nu^2))^(1/4) = 1.8 mm away (nu ~ 1/2).
  test::Tube t = test::make_tube(0.01, 0.0105, 0.04, 1, 32, 48);
  const Case c = write_tube_case(kDir / "ring", t, -1, 0.02, 0.2);
  SectionReferenceOptions o;
  o.free_radius = 2.5;
  const auto start = std::chrono::steady_clock::now();
  const SectionReference ref = static_section_area(c, 1, 2.0, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(ref.converged);

  const auto [q, s] = free_ring_stretches(400, 4000, 40000, 0.8);
  const double a = free_ring_inner_radius(t.A, t.B, 400, 4000, 40000, 0.8);
  const double ratio_closed = a * a / (t.A * t.A);
  const double ratio = ref.static_area_m2 / ref.rest_area_m2;
  RecordProperty("rest_area_m2", test::sci(ref.rest_area_m2));
  RecordProperty("static_area_m2", test::sci(ref.static_area_m2));
  RecordProperty("area_ratio", test::sci(ratio));
  RecordProperty("area_ratio_free_ring", test::sci(ratio_closed));
  RecordProperty("hoop_stretch_free_ring", test::sci(s));
  RecordProperty("radial_stretch_free_ring", test::sci(q));
  RecordProperty("newton_iterations", ref.newton_iterations);
  RecordProperty("seconds", test::sci(seconds));
  // The plane cuts the flat quads between node lines: the inscribed 32-gon, to round-off.
  EXPECT_NEAR(ref.rest_area_m2, polygon_area(32, t.A), 1e-12 * ref.rest_area_m2);
  // The fibers (C'/lambda^2 = 6.25 kPa against C = 400 Pa) pull the ring most of the way to lambda.
  EXPECT_GT(s, 0.8);
  EXPECT_LT(s, 0.85);
  EXPECT_LT(ref.static_area_m2, ref.rest_area_m2);
  // The thin-ring reading errs by O(((B - A)/A)^2) = 0.25% at most (the incompressible thick
  // ring, integrated through the wall, differs from it by 0.01%); the mesh adds ~0.05%.
  EXPECT_NEAR(ratio, ratio_closed, 3e-3 * ratio_closed);
}

TEST(StaticSectionArea, ContractedBandIsExactOnTheSubMeshAndInsensitiveToTheFixedNodes) {
  // A = 5 mm, wall 1 mm, 60 mm long; the band 25 < z < 35 mm at lambda = 0.8; plane 2 at z = 30 mm.
  test::Tube t = test::make_tube(0.005, 0.006, 0.06, 1, 24, 40);
  const Case c = write_tube_case(kDir / "band", t, 0.025, 0.035, 0.2);
  SectionReferenceOptions near, far;
  near.free_radius = 3;
  far.free_radius = 5;
  const SectionReference ref = static_section_area(c, 2, 2.0);
  const SectionReference ref_near = static_section_area(c, 2, 2.0, near);
  const SectionReference ref_far = static_section_area(c, 2, 2.0, far);
  ASSERT_TRUE(ref.converged && ref_near.converged && ref_far.converged);
  const double ratio = ref.static_area_m2 / ref.rest_area_m2;

  // The same problem on the whole mesh: every node farther than 4 A from the plane's origin fixed.
  ElasticModel model(t.s.mesh.nodes, t.s.mesh.tets, t.s.fiber, element_materials(t.s, c.structure->materials));
  Eigen::VectorXd lambda;
  c.structure->activation.element_rest_lengths(t.s.activation_plane, 2.0, lambda);
  model.set_fiber_rest_lengths(lambda);
  const Eigen::Vector3d origin(0, 0, 0.03);
  std::vector<char> fixed(static_cast<std::size_t>(3 * t.s.mesh.nodes.rows()), 0);
  for (Eigen::Index i = 0; i < t.s.mesh.nodes.rows(); ++i)
    for (int k = 0; k < 3; ++k)
      fixed[static_cast<std::size_t>(3 * i + k)] = (t.s.mesh.nodes.row(i).transpose() - origin).norm() > 4 * t.A;
  geom::Points3 x = t.s.mesh.nodes;
  StaticOptions opt;
  opt.load_steps = 2;
  ASSERT_TRUE(solve_static(model, fixed, nullptr, x, opt).converged);
  const CavityMonitor cavity(t.s.mesh, {"CM"}, c.flow.grid.h, "tube");
  SectionMonitor monitor({geom::read_planes_file(c.structure->sections).planes[1]}, cavity.wall(), t.s.mesh.nodes,
                         c.flow.grid.h);
  FaceField zero;
  zero.resize(c.flow.grid);
  std::vector<SectionMeasure> out;
  monitor.measure(x, zero, MacInteraction(c.flow.grid, c.structure->coupling.kernel), out);
  const double whole_mesh_area = out.at(0).area;

  const double a = free_ring_inner_radius(t.A, t.B, 400, 4000, 40000, 0.8);
  RecordProperty("area_ratio", test::sci(ratio));
  RecordProperty("area_ratio_uniform_ring", test::sci(a * a / (t.A * t.A)));
  RecordProperty("area_ratio_free_radius_3", test::sci(ref_near.static_area_m2 / ref_near.rest_area_m2));
  RecordProperty("area_ratio_free_radius_5", test::sci(ref_far.static_area_m2 / ref_far.rest_area_m2));
  RecordProperty("sub_mesh_vs_whole_mesh", test::sci(ref.static_area_m2 / whole_mesh_area - 1));
  RecordProperty("free_nodes", ref.free_nodes);
  EXPECT_NEAR(ref.rest_area_m2, polygon_area(24, t.A), 1e-12 * ref.rest_area_m2);
  EXPECT_LT(ratio, 0.9);
  // Passive wall on both sides holds the band open: not as narrow as a ring contracted everywhere.
  EXPECT_GT(ratio, a * a / (t.A * t.A));
  EXPECT_NEAR(ref.static_area_m2, whole_mesh_area, 1e-9 * whole_mesh_area);
  // Fixing the nodes 3 or 5 radii out instead of 4 changes the contraction (1 - ratio) by less
  // than 2% of itself: the clamp's hold on the band's axial growth, not the band, is what moves.
  const double contraction = 1 - ratio;
  EXPECT_NEAR(1 - ref_near.static_area_m2 / ref_near.rest_area_m2, contraction, 0.02 * contraction);
  EXPECT_NEAR(1 - ref_far.static_area_m2 / ref_far.rest_area_m2, contraction, 0.02 * contraction);
  // Before the hold starts (lambda = 1 at t = 0) the static state is the reference.
  EXPECT_NEAR(static_section_area(c, 2, 0.0).static_area_m2, ref.rest_area_m2, 1e-12 * ref.rest_area_m2);
}

TEST(StaticSectionArea, RefusesMissingPlanesAndAFloatingWall) {
  test::Tube t = test::make_tube(0.005, 0.006, 0.06, 1, 24, 40);
  const Case c = write_tube_case(kDir / "errors", t, 0.025, 0.035, 0.2);
  EXPECT_THROW(static_section_area(c, 4, 2.0), core::InputError);
  Case no_sections = c;
  no_sections.structure->sections.clear();
  EXPECT_THROW(static_section_area(no_sections, 2, 2.0), core::InputError);
  SectionReferenceOptions everything_free;
  everything_free.free_radius = 20;  // 100 mm: the whole tube, nothing holds it
  EXPECT_THROW(static_section_area(c, 2, 2.0, everything_free), std::invalid_argument);
}
