// libgeom's CAD and mesh stages on a shape with closed-form volumes: a straight stomach with
// circular sections is a cylinder capped by a half spheroid, and each wall shell is the same
// shape grown by its thickness. Coarse meshes keep each test to a few seconds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <gmsh.h>

#include "libgeom/cad/cad_stages.hpp"
#include "libgeom/cad/gmsh_session.hpp"
#include "libgeom/core/progress.hpp"
#include "libgeom/mesh/mesher.hpp"
#include "libgeom/mesh/msh_io.hpp"
#include "libgeom/model/stomach_model.hpp"

using namespace gisim::geom;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLength = 0.10, kRadius = 0.03, kCapDepth = 0.02, kCm = 0.003, kLm = 0.0025;

/// Straight centerline down -z of length kLength, 14 circular sections of radius kRadius, a
/// fundus dome of depth kCapDepth, uniform CM and LM; no pylorus refinement.
GeometryParams straight_stomach(double mesh_size) {
  GeometryParams p;
  p.source = "straight test stomach";
  for (int i = 0; i <= 4; ++i) p.stomach.centerline_xz.emplace_back(0.0, -kLength * i / 4);
  p.stomach.fundus_cap_depth = kCapDepth;
  p.stomach.cm_thickness = kCm;
  p.stomach.lm_thickness = kLm;
  for (int i = 0; i < 14; ++i) {
    SectionParams s;
    s.name = "plane_" + std::to_string(i + 1);
    s.position = i / 13.0;
    s.semi_major = s.semi_minor = kRadius;
    s.cm_thickness = kCm;
    s.lm_thickness = kLm;
    p.stomach.sections.push_back(s);
  }
  p.mesh.size = mesh_size;
  p.mesh.pylorus_size_factor = 1.0;
  return p;
}

/// Cylinder of radius r and length kLength plus a half spheroid of radius r and depth d [m^3].
double capped_cylinder(double r, double d) { return kPi * r * r * kLength + 2.0 / 3.0 * kPi * r * r * d; }
double cavity_closed_form() { return capped_cylinder(kRadius, kCapDepth); }
double cm_closed_form() { return capped_cylinder(kRadius + kCm, kCapDepth + kCm) - cavity_closed_form(); }
double lm_closed_form() {
  return capped_cylinder(kRadius + kCm + kLm, kCapDepth + kCm + kLm) - capped_cylinder(kRadius + kCm, kCapDepth + kCm);
}

}  // namespace

/// Samples every boundary face of solid `tag` and checks it is the capped cylinder of radius r
/// and dome depth d: the lateral face on the cylinder over z in [-kLength, 0], the dome on the
/// half spheroid above z = 0, one flat end on z = -kLength bounded by the circle of radius r. Returns the largest
/// deviation [m].
double capped_cylinder_deviation(int tag, double r, double d) {
  gmsh::model::occ::synchronize();
  gmsh::vectorpair faces;
  gmsh::model::getBoundary({{3, tag}}, faces, false, false, false);
  double deviation = 0;
  int planes = 0, on_cylinder = 0, on_dome = 0;
  for (const auto& [dim, face] : faces) {
    std::string type;
    gmsh::model::getType(2, face, type);
    if (type == "Plane") {
      // A flat end: its rim lies on the circle of radius r at z = -kLength.
      ++planes;
      gmsh::vectorpair rim;
      gmsh::model::getBoundary({{2, face}}, rim, false, false, false);
      for (const auto& [cdim, curve] : rim) {
        std::vector<double> lo, hi;
        gmsh::model::getParametrizationBounds(1, std::abs(curve), lo, hi);
        for (int i = 0; i <= 48; ++i) {
          std::vector<double> xyz;
          gmsh::model::getValue(1, std::abs(curve), {lo[0] + (hi[0] - lo[0]) * i / 48}, xyz);
          deviation = std::max({deviation, std::abs(std::hypot(xyz[0], xyz[1]) - r), std::abs(xyz[2] + kLength)});
        }
      }
      continue;
    }
    std::vector<double> lo, hi;
    gmsh::model::getParametrizationBounds(2, face, lo, hi);
    for (int i = 0; i <= 24; ++i)
      for (int j = 0; j <= 24; ++j) {
        std::vector<double> xyz;
        gmsh::model::getValue(2, face, {lo[0] + (hi[0] - lo[0]) * i / 24, lo[1] + (hi[1] - lo[1]) * j / 24}, xyz);
        const double rho = std::hypot(xyz[0], xyz[1]), z = xyz[2];
        if (z < -1e-9) {
          ++on_cylinder;
          deviation = std::max({deviation, std::abs(rho - r), std::max(0.0, -kLength - z)});
        } else {
          ++on_dome;
          // Distance to the spheroid to first order: |F| / |grad F| with F = (rho/r)^2 + (z/d)^2 - 1.
          const double f = std::pow(rho / r, 2) + std::pow(z / d, 2) - 1;
          deviation = std::max(deviation, std::abs(f) / std::hypot(2 * rho / (r * r), 2 * z / (d * d)));
        }
      }
  }
  EXPECT_EQ(planes, 1);
  EXPECT_GT(on_cylinder, 0);
  EXPECT_GT(on_dome, 0);
  return deviation;
}

TEST(CadStages, StomachSolidsOfCircularSectionsAreCappedCylinders) {
  const GeometryParams params = straight_stomach(0.005);
  const StomachLayout layout(params.stomach, params.source);
  const GmshSession session(0);
  const StomachSolids solids = stomach_solids(layout);
  // Each shell is the cavity grown by its wall thickness, to OpenCASCADE's tolerance (1e-7 m).
  EXPECT_LT(capped_cylinder_deviation(solids.cavity, kRadius, kCapDepth), 1e-7);
  EXPECT_LT(capped_cylinder_deviation(solids.cm_outer, kRadius + kCm, kCapDepth + kCm), 1e-7);
  EXPECT_LT(capped_cylinder_deviation(solids.lm_outer, kRadius + kCm + kLm, kCapDepth + kCm + kLm), 1e-7);
  // OpenCASCADE's mass (what CadModel reports) integrates the loft's B-spline faces with a fixed
  // Gauss order and comes out 0.86% high here although the surface is exact (a surface mesh of
  // it converges to the closed form as h^2); the bound is that quadrature's, not the shape's.
  EXPECT_NEAR(occ_mass(3, solids.cavity) / cavity_closed_form() - 1, 0.0, 0.01);
}

TEST(CadStages, EsophagusSolidsAreCoaxialCylinders) {
  const GeometryParams params = straight_stomach(0.005);
  const StomachLayout layout(params.stomach, params.source);
  EsophagusParams ep;
  ep.lumen_radius = 0.004;
  ep.layers = {{"esophagus_mucosa", 0.001}, {"esophagus_CM", 0.0015}, {"esophagus_LM", 0.001}};
  ep.length = 0.05;
  ep.les_offset = 0.01;
  ep.les_length = 0.02;
  const EsophagusFrame frame = esophagus_frame(layout, ep);
  EXPECT_NEAR(frame.outer_radius, 0.0075, 1e-15);
  EXPECT_NEAR(frame.direction.norm(), 1.0, 1e-15);
  const GmshSession session(0);
  const EsophagusSolids solids = esophagus_solids(ep, frame, kCm + kLm, false);
  ASSERT_EQ(solids.layers.size(), 3u);
  EXPECT_NEAR(occ_mass(3, solids.lumen) / (kPi * 0.004 * 0.004 * 0.05) - 1, 0.0, 1e-9);
  const double outer[3] = {0.005, 0.0065, 0.0075};
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(occ_mass(3, solids.layers[i]) / (kPi * outer[i] * outer[i] * 0.05) - 1, 0.0, 1e-9) << i;
  EXPECT_NEAR(occ_mass(3, solids.les_band) / (kPi * std::pow(1.5 * 0.0075, 2) * 0.02) - 1, 0.0, 1e-9);
  // In the combined model the tube reaches 3 wall thicknesses plus its radius into the cavity.
  const EsophagusSolids into = esophagus_solids(ep, frame, kCm + kLm, true);
  const double below = 3 * (kCm + kLm) + 0.0075;
  EXPECT_NEAR(occ_mass(3, into.lumen) / (kPi * 0.004 * 0.004 * (0.05 + below)) - 1, 0.0, 1e-9);
}

TEST(CadStages, BuildCadGivesConformingLayersWithClosedFormVolumesAndNamedFaces) {
  const GeometryParams params = straight_stomach(0.005);
  const StomachLayout layout(params.stomach, params.source);
  const GmshSession session(0);
  const CadModel cad = build_cad(params, layout, ModelKind::stomach);
  ASSERT_EQ(cad.regions.size(), 2u);
  EXPECT_EQ(cad.regions[0].name, "CM");
  EXPECT_EQ(cad.regions[1].name, "LM");
  // Within OpenCASCADE's quadrature error of the loft (see above).
  EXPECT_NEAR(cad.cavity_volume / cavity_closed_form() - 1, 0.0, 0.01);
  EXPECT_NEAR(cad.region_volumes[0] / cm_closed_form() - 1, 0.0, 0.01);
  EXPECT_NEAR(cad.region_volumes[1] / lm_closed_form() - 1, 0.0, 0.01);
  std::printf("CAD / closed form - 1: cavity %.2e, CM %.2e, LM %.2e\n", cad.cavity_volume / cavity_closed_form() - 1,
              cad.region_volumes[0] / cm_closed_form() - 1, cad.region_volumes[1] / lm_closed_form() - 1);
  std::set<std::string> names;
  for (const auto& s : cad.surfaces) names.insert(s.name);
  EXPECT_EQ(names, (std::set<std::string>{"CM_LM_interface", "cavity", "cavity_end", "duodenal_end", "outer"}));
}

TEST(MeshStage, MeshOfTheStraightStomachMatchesTheCadVolumesWithPositiveTets) {
  const GeometryParams params = straight_stomach(0.005);
  const StomachLayout layout(params.stomach, params.source);
  const GmshSession session(0);
  const CadModel cad = build_cad(params, layout, ModelKind::stomach);
  const TetMesh mesh = generate_mesh(cad, params, layout, ModelKind::stomach, 1);
  ASSERT_EQ(mesh.region_names, (std::vector<std::string>{"CM", "LM"}));
  for (const char* s : {"CM_LM_interface", "cavity", "cavity_end", "duodenal_end", "outer"})
    EXPECT_GE(mesh.surface_index(s), 0) << s;
  double min_volume = HUGE_VAL;
  for (long e = 0; e < mesh.tets.rows(); ++e) {
    const auto t = mesh.tets.row(e);
    min_volume = std::min(min_volume, tet_signed_volume(mesh.nodes.row(t(0)), mesh.nodes.row(t(1)),
                                                        mesh.nodes.row(t(2)), mesh.nodes.row(t(3))));
  }
  EXPECT_GT(min_volume, 0.0);
  // Both faces of a wall lose the same chord sagitta, so the wall's volume error is of higher
  // order than the cavity's ((h/r)^2/6 = 0.46% at 5 mm).
  const double closed[2] = {cm_closed_form(), lm_closed_form()};
  for (int r = 0; r < 2; ++r) {
    const double v = region_volume(mesh, r);
    EXPECT_NEAR(v / cad.region_volumes[r] - 1, 0.0, 0.01) << mesh.region_names[r];
    EXPECT_NEAR(v / closed[r] - 1, 0.0, 0.0046) << mesh.region_names[r];
  }
  std::printf(
      "straight stomach at 5 mm: %ld tets; mesh/CAD - 1: CM %.2e, LM %.2e; mesh/closed form - 1: CM %.2e, LM %.2e\n",
      static_cast<long>(mesh.tets.rows()), region_volume(mesh, 0) / cad.region_volumes[0] - 1,
      region_volume(mesh, 1) / cad.region_volumes[1] - 1, region_volume(mesh, 0) / closed[0] - 1,
      region_volume(mesh, 1) / closed[1] - 1);
}

TEST(StomachModel, BuildModelChecksEverySurfaceAndWritesOnlyTheListedFiles) {
  const GeometryParams params = straight_stomach(0.006);
  const fs::path out = fs::temp_directory_path() / ("gisim_model_outputs_" + std::to_string(::getpid()));
  fs::remove_all(out);
  gisim::core::Progress progress("test", kModelPhases, true);
  const OutputOptions options{"straight", "stl"};
  std::vector<std::string> names;
  long tets = 0;
  {
    const GmshSession session(0);
    const StomachModel model = build_model(session, params, {ModelKind::stomach, 1}, progress);
    ASSERT_EQ(model.checks.size(), 3u);
    EXPECT_EQ(model.checks[2].surface, "cavity");
    for (const auto& c : model.checks) {
      EXPECT_TRUE(c.report.closed) << c.surface;
      EXPECT_TRUE(c.report.outward) << c.surface;
      EXPECT_EQ(c.report.self_intersecting_pairs, 0) << c.surface;
    }
    // The fluid space's closed boundary encloses the cavity less the chord sagitta of its
    // triangles: about (h/r)^2/6 = 0.67% at 6 mm.
    const double enclosed = model.checks[2].report.enclosed_volume / cavity_closed_form() - 1;
    EXPECT_LT(enclosed, 0.0);
    EXPECT_GT(enclosed, -0.01);
    std::printf("fluid boundary at 6 mm encloses closed form %+.2e\n", enclosed);
    EXPECT_TRUE(model.measured);
    write_model_outputs(session, model, out.string(), options, progress);
    names = model_output_names(model, options);
    tets = model.mesh.tets.rows();
  }
  std::vector<std::string> written;
  for (const auto& entry : fs::directory_iterator(out)) written.push_back(entry.path().filename().string());
  std::sort(written.begin(), written.end());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(written, names);  // no staging folder, no temporary file
  // Six phases, each timed, and the .msh reads back as the mesh that was built.
  EXPECT_EQ(progress.timings().size(), static_cast<std::size_t>(kModelPhases));
  EXPECT_EQ(read_msh((out / "straight.msh").string()).tets.rows(), tets);
  fs::remove_all(out);
}
