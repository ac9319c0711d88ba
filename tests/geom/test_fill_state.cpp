// Fill states (issue 17): the default anatomy mapped to cavity volumes from 0.2 to 2.5 L.
// FillStateDesign checks the mapping on the construction curves (a fraction of a second each).
// FillStateMesh builds 6 mm models through build_model with one Gmsh thread, so that the meshes
// and their figures are reproducible, and holds each fill state's volume, element quality, wall
// thickness and LM fibers to bounds relative to the default stomach's figures at the same mesh
// size (kReference; the first mesh test checks they still describe the default). The mesh tests
// take 9-20 s each on one core.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "libfiber/assign/fiber_assign.hpp"
#include "libgeom/cad/gmsh_session.hpp"
#include "libgeom/core/json_reader.hpp"
#include "libgeom/core/progress.hpp"
#include "libgeom/io/planes_file.hpp"
#include "libgeom/model/stomach_model.hpp"
#include "libgeom/stomach/fill_state.hpp"

using namespace gisim::geom;

namespace {

const std::string kDefaults = std::string(GISIM_DATA_DIR) + "/stomach.json";
constexpr double kLitre = 1e-3;  // [m^3]
const std::string kMeshSize = "mesh.size=0.006";

GeometryParams with_fill(double volume, std::vector<std::string> overrides = {}) {
  overrides.push_back("stomach.fill_volume=" + nlohmann::json(volume).dump());
  return read_geometry_params(kDefaults, overrides);
}

std::string fill_error(const StomachParams& stomach) {
  try {
    fill_stomach(stomach, "stomach.json");
  } catch (const gisim::core::InputError& e) {
    return e.what();
  }
  return "";
}

double arc_length_between(const StomachLayout& layout, int plane_a, int plane_b) {
  return layout.plane(plane_b).arc_length - layout.plane(plane_a).arc_length;
}

}  // namespace

TEST(FillStateDesign, ReachesEveryVolumeFrom200mLTo2500mLTo1e6) {
  for (double litres : {0.2, 0.25, 0.85, 1.5, 2.5}) {
    const GeometryParams p = with_fill(litres * kLitre);
    const StomachLayout layout(p.stomach, p.source);  // also: no overlap on the inner bend
    EXPECT_NEAR(design_cavity_volume(layout) / (litres * kLitre), 1.0, 1e-6) << litres << " L";
    EXPECT_NEAR(p.fill.design_volume / (litres * kLitre), 1.0, 1e-6) << litres << " L";
  }
}

TEST(FillStateDesign, NonDistensibleSectionsKeepTheirSemiAxesAndSpacingExactly) {
  const GeometryParams given = read_geometry_params(kDefaults);
  const StomachLayout given_layout(given.stomach, given.source);
  for (double litres : {0.2, 1.5, 2.5}) {
    const GeometryParams p = with_fill(litres * kLitre);
    const StomachLayout layout(p.stomach, p.source);
    for (std::size_t k = 0; k < p.stomach.sections.size(); ++k) {
      const SectionParams &s = p.stomach.sections[k], &g = given.stomach.sections[k];
      if (g.distensibility != 0) continue;
      EXPECT_EQ(s.semi_major, g.semi_major) << g.name << " at " << litres << " L";
      EXPECT_EQ(s.semi_minor, g.semi_minor) << g.name << " at " << litres << " L";
    }
    // Pyloric canal (11) to duodenum (14): the sphincter region keeps its length, so the activation bands of
    // planes 12 and 13 (8 mm apart) stay disjoint in every fill state.
    for (int k = 11; k < 14; ++k)
      EXPECT_NEAR(arc_length_between(layout, k, k + 1), arc_length_between(given_layout, k, k + 1), 1e-9)
          << "planes " << k << "-" << k + 1 << " at " << litres << " L";
  }
}

TEST(FillStateDesign, NoSectionBecomesNarrowerThanThePylorus) {
  for (double litres : {0.2, 0.25}) {
    const GeometryParams p = with_fill(litres * kLitre);
    const SectionParams& pylorus = p.stomach.sections[11];
    for (int k = 1; k < 11; ++k) {
      EXPECT_GE(p.stomach.sections[k].semi_major, pylorus.semi_major) << p.stomach.sections[k].name;
      EXPECT_GE(p.stomach.sections[k].semi_minor, pylorus.semi_minor) << p.stomach.sections[k].name;
    }
  }
}

// The old stomach.target_volume scaled the semi-minor axes of planes 2-11 alone: at 250 mL the pyloric canal
// became 2.4 mm across the minor axis against the pylorus' 8 mm, and every section flattened. Now the sections keep
// their shape, and the canal its size.
TEST(FillStateDesign, At250mLSectionsKeepTheirShapeAndTheCanalItsSize) {
  const GeometryParams given = read_geometry_params(kDefaults);
  const GeometryParams p = with_fill(0.25 * kLitre);
  for (std::size_t k = 0; k < p.stomach.sections.size(); ++k) {
    const SectionParams &s = p.stomach.sections[k], &g = given.stomach.sections[k];
    EXPECT_NEAR(s.semi_minor / s.semi_major, g.semi_minor / g.semi_major, 1e-12) << g.name;
  }
  EXPECT_EQ(p.stomach.sections[10].semi_minor, 0.012);  // pyloric canal, 24 mm across
  EXPECT_LT(p.fill.lateral_factor, 1.0);
}

TEST(FillStateDesign, DistensiblePartsLengthenByTheAxialFactor) {
  const GeometryParams given = read_geometry_params(kDefaults);
  const GeometryParams p = with_fill(1.5 * kLitre);
  const StomachLayout given_layout(given.stomach, given.source), layout(p.stomach, p.source);
  const FillState& f = p.fill;
  EXPECT_GT(f.lateral_factor, 1.0);
  EXPECT_NEAR(f.axial_factor, std::pow(f.lateral_factor, 0.5), 1e-12);
  EXPECT_NEAR(p.stomach.fundus_cap_depth, f.axial_factor * given.stomach.fundus_cap_depth, 1e-12);
  // Planes 1-5 are fully distensible: the centerline between them lengthens by the axial factor.
  EXPECT_NEAR(arc_length_between(layout, 1, 5) / arc_length_between(given_layout, 1, 5), f.axial_factor, 1e-6);
  // The centerline keeps its shape: every control point moves away from the first one by the same factor.
  const auto &c = p.stomach.centerline_xz, &c0 = given.stomach.centerline_xz;
  for (std::size_t i = 1; i < c.size(); ++i)
    EXPECT_NEAR((c[i] - c[0]).norm() / (c0[i] - c0[0]).norm(), f.centerline_factor, 1e-12) << "point " << i;
}

TEST(FillStateDesign, ConserveVolumeKeepsTheWallVolumeTo1e3) {
  const GeometryParams given = read_geometry_params(kDefaults);
  const double given_wall = design_wall_volume(StomachLayout(given.stomach, given.source));
  for (double litres : {0.25, 1.5}) {
    const GeometryParams p = with_fill(litres * kLitre, {"stomach.fill_wall=conserve_volume"});
    const double wall = design_wall_volume(StomachLayout(p.stomach, p.source));
    EXPECT_NEAR(wall / given_wall, 1.0, 1e-3) << litres << " L";
    // A larger stomach has a thinner wall; the pylorus and the duodenum keep theirs.
    EXPECT_EQ(p.fill.wall_factor<1, litres> 0.85) << litres << " L";
    EXPECT_NEAR(p.stomach.sections[2].cm_thickness, p.fill.wall_factor * 0.00275, 1e-12);
    for (int k = 10; k < 14; ++k) {
      EXPECT_EQ(p.stomach.sections[k].cm_thickness, given.stomach.sections[k].cm_thickness) << k;
      EXPECT_EQ(p.stomach.sections[k].lm_thickness, given.stomach.sections[k].lm_thickness) << k;
    }
    // "constant" leaves every layer as given.
    const GeometryParams constant = with_fill(litres * kLitre);
    EXPECT_EQ(constant.stomach.sections[2].cm_thickness, 0.00275);
    EXPECT_EQ(constant.fill.wall_factor, 1.0);
  }
}

TEST(FillStateDesign, UnreachableVolumeGivesOneLineWithTheReachableRange) {
  try {
    with_fill(0.009);
    FAIL() << "9 L accepted";
  } catch (const gisim::core::InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(m.find(kDefaults + ": field 'stomach.fill_volume' = 0.009: allowed 0 (the sections as given) or "),
              std::string::npos)
        << m;
    EXPECT_NE(m.find(" m^3 ("), std::string::npos) << m;
    EXPECT_NE(m.find("overlap on the centerline's inner bend"), std::string::npos) << m;
  }
  // A pyloric canal made distensible would narrow below the pylorus first: that, not the canal, gives.
  GeometryParams p = read_geometry_params(kDefaults);
  p.stomach.sections[10].distensibility = 1;
  p.stomach.fill_volume = 0.2 * kLitre;
  const std::string m = fill_error(p.stomach);
  EXPECT_NE(m.find("stomach.json: field 'stomach.fill_volume' = 0.0002: allowed 0 (the sections as given) or "),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("section 'pyloric_canal' would become narrower than the pylorus"), std::string::npos) << m;
  // Nothing distensible: only the given volume.
  for (auto& s : p.stomach.sections) s.distensibility = 0;
  EXPECT_NE(fill_error(p.stomach).find("no section is distensible"), std::string::npos);
}

TEST(FillStateDesign, FillKeysAreValidatedLikeTheRestOfTheFile) {
  auto error_of = [](const std::string& assignment) {
    try {
      read_geometry_params(kDefaults, {assignment});
    } catch (const gisim::core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("stomach.fill_wall=thin")
                .find("field 'stomach.fill_wall' = \"thin\": must be one of: constant, "
                      "conserve_volume"),
            std::string::npos);
  EXPECT_NE(error_of("stomach.fill_axial_exponent=2").find("field 'stomach.fill_axial_exponent' = 2: allowed [0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of("stomach.fill_volume=-0.001").find("field 'stomach.fill_volume' = -0.001: allowed [0, 0.01]"),
            std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Mesh level: 6 mm (kMeshSize), one thread.

namespace {

/// The default stomach at 6 mm, one Gmsh thread (this commit's mesher: 31.5 k tets in 13 s).
struct Reference {
  double gamma_min_cm = 0.358, gamma_min_lm = 0.154;  // gamma = 3 r_in / r_circ
  double gamma_mean_cm = 0.757, gamma_mean_lm = 0.768;
  double wall_volume = 3.2002e-4;                           // CM + LM on the mesh [m^3]
  double lm_axis_p95_deg = 36.3, lm_in_wall_p95_deg = 4.6;  // fiber-assign's LM angle to the centerline tangent
} const kReference;

// The bounds, as fractions of the reference.
constexpr double kVolumeTolerance = 0.02;  // mesh cavity volume against the requested one (the issue's)
constexpr double kGammaMinFraction = 0.3;  // one tet; the old scaling's 250 mL: 0.017 / 0.013 (0.05 / 0.09)
constexpr double kGammaMeanFraction = 0.97;
constexpr double kThicknessMean = 0.03;  // planes 3-10 mean, measured against design (default: -1.2%)
constexpr double kThicknessWorstPlane = 0.05;
// LM fibers: the angle to the axis grows with the dome's and body's bulge (the wall leans away from the axis);
// projected into the wall it is the fiber's own turn. The old scaling's 250 mL: 56.1 deg (1.55 x), in the wall
// 18.3 deg (4.0 x).
constexpr double kLmAxisP95Factor = 1.3;
constexpr double kLmInWallP95Factor = 1.25;

struct Built {
  StomachModel model;
  double seconds = 0;
};

Built build(const GeometryParams& params) {
  const auto start = std::chrono::steady_clock::now();
  gisim::core::Progress progress("test", kModelPhases, true);
  const GmshSession session(0, 1);
  Built b{build_model(session, params, {ModelKind::stomach, 1}, progress), 0};
  b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return b;
}

const RegionQuality& region(const StomachModel& m, const std::string& name) {
  for (const auto& q : m.quality)
    if (q.region == name) return q;
  throw std::runtime_error("no region " + name);
}

gisim::fiber::LayerQuality lm_fibers(const StomachModel& m) {
  const PlanesFile planes = make_planes_file(m.layout, m.params, ModelKind::stomach);
  const std::string params_path = std::string(GISIM_DATA_DIR) + "/fibers.json";
  const gisim::fiber::FiberParams params = gisim::fiber::read_fiber_params(params_path);
  const gisim::fiber::GuideCurvesFile curves =
      gisim::fiber::read_guide_curves_file(std::string(GISIM_DATA_DIR) + "/lm_guide_curves.json");
  const gisim::fiber::FiberInputs in{&m.mesh, &planes, &params, &curves, "mesh", "planes", params_path};
  for (const auto& q : gisim::fiber::assign_fibers(in, [](const std::string&) {}).quality)
    if (q.name == "LM") return q;
  throw std::runtime_error("no LM fibers");
}

double wall_volume(const StomachModel& m) { return region(m, "CM").volume + region(m, "LM").volume; }

/// Volume, element quality and wall thickness of a fill state's mesh against the bounds.
void expect_fill_state_bounds(const Built& b, double requested) {
  const StomachModel& m = b.model;
  const double volume_error = m.measurements.table1.cavity_volume / requested - 1;
  EXPECT_LT(std::abs(volume_error), kVolumeTolerance) << "mesh cavity " << m.measurements.table1.cavity_volume;
  const RegionQuality &cm = region(m, "CM"), &lm = region(m, "LM");
  EXPECT_GE(cm.gamma_min, kGammaMinFraction * kReference.gamma_min_cm);
  EXPECT_GE(lm.gamma_min, kGammaMinFraction * kReference.gamma_min_lm);
  EXPECT_GE(cm.gamma_mean, kGammaMeanFraction * kReference.gamma_mean_cm);
  EXPECT_GE(lm.gamma_mean, kGammaMeanFraction * kReference.gamma_mean_lm);
  double cm_design = 0, cm_measured = 0, lm_design = 0, lm_measured = 0, worst = 0;
  for (const auto& pm : m.measurements.planes) {
    if (pm.samples == 0) continue;
    const SectionParams& s = m.params.stomach.sections[static_cast<std::size_t>(pm.index - 1)];
    cm_design += s.cm_thickness;
    cm_measured += pm.cm_mean;
    lm_design += s.lm_thickness;
    lm_measured += pm.lm_mean;
    worst = std::max({worst, std::abs(pm.cm_mean / s.cm_thickness - 1), std::abs(pm.lm_mean / s.lm_thickness - 1)});
  }
  EXPECT_LT(std::abs(cm_measured / cm_design - 1), kThicknessMean);
  EXPECT_LT(std::abs(lm_measured / lm_design - 1), kThicknessMean);
  EXPECT_LT(worst, kThicknessWorstPlane);
  std::printf(
      "fill %.3g L: design %.6g L, mesh %.5g L (%+.2f%%); lateral %.4f axial %.4f centerline %.4f wall x%.4f; "
      "gamma min/mean CM %.3f/%.3f LM %.3f/%.3f; thickness mean CM %+.2f%% LM %+.2f%%, worst plane %.2f%%; "
      "wall volume %.5g m^3; %.1f s\n",
      requested / kLitre, m.params.fill.design_volume / kLitre, m.measurements.table1.cavity_volume / kLitre,
      100 * volume_error, m.params.fill.lateral_factor, m.params.fill.axial_factor, m.params.fill.centerline_factor,
      m.params.fill.wall_factor, cm.gamma_min, cm.gamma_mean, lm.gamma_min, lm.gamma_mean,
      100 * (cm_measured / cm_design - 1), 100 * (lm_measured / lm_design - 1), 100 * worst, wall_volume(m), b.seconds);
}

void expect_lm_fiber_bounds(const StomachModel& m) {
  const gisim::fiber::LayerQuality lm = lm_fibers(m);
  EXPECT_LE(lm.axis_deviation.p95, kLmAxisP95Factor * kReference.lm_axis_p95_deg);
  EXPECT_LE(lm.axis_in_wall_angle.p95, kLmInWallP95Factor * kReference.lm_in_wall_p95_deg);
  std::printf("  LM fibers: angle to the axis P95 %.1f deg, in the wall P95 %.1f deg\n", lm.axis_deviation.p95,
              lm.axis_in_wall_angle.p95);
}

}  // namespace

TEST(FillStateMesh, DefaultStomachStillHasTheReferenceFigures) {
  const Built b = build(read_geometry_params(kDefaults, {kMeshSize}));
  const StomachModel& m = b.model;
  EXPECT_NEAR(region(m, "CM").gamma_min, kReference.gamma_min_cm, 0.3 * kReference.gamma_min_cm);
  EXPECT_NEAR(region(m, "LM").gamma_min, kReference.gamma_min_lm, 0.3 * kReference.gamma_min_lm);
  EXPECT_NEAR(region(m, "CM").gamma_mean, kReference.gamma_mean_cm, 0.01);
  EXPECT_NEAR(region(m, "LM").gamma_mean, kReference.gamma_mean_lm, 0.01);
  EXPECT_NEAR(wall_volume(m) / kReference.wall_volume, 1.0, 1e-3);
  const gisim::fiber::LayerQuality lm = lm_fibers(m);
  EXPECT_NEAR(lm.axis_deviation.p95, kReference.lm_axis_p95_deg, 1.0);
  EXPECT_NEAR(lm.axis_in_wall_angle.p95, kReference.lm_in_wall_p95_deg, 0.5);
  std::printf(
      "default: gamma min/mean CM %.3f/%.3f LM %.3f/%.3f, wall volume %.5g m^3, LM P95 %.1f / %.1f deg; %.1f s\n",
      region(m, "CM").gamma_min, region(m, "CM").gamma_mean, region(m, "LM").gamma_min, region(m, "LM").gamma_mean,
      wall_volume(m), lm.axis_deviation.p95, lm.axis_in_wall_angle.p95, b.seconds);
}

TEST(FillStateMesh, Fill250mLHoldsVolumeQualityThicknessAndLmFibers) {
  const Built b = build(with_fill(0.25 * kLitre, {kMeshSize}));
  expect_fill_state_bounds(b, 0.25 * kLitre);
  expect_lm_fiber_bounds(b.model);
}

TEST(FillStateMesh, Fill850mLHoldsVolumeQualityAndThickness) {
  const Built b = build(with_fill(0.85 * kLitre, {kMeshSize}));
  expect_fill_state_bounds(b, 0.85 * kLitre);
}

TEST(FillStateMesh, Fill1500mLHoldsVolumeQualityThicknessAndLmFibers) {
  const Built b = build(with_fill(1.5 * kLitre, {kMeshSize}));
  expect_fill_state_bounds(b, 1.5 * kLitre);
  expect_lm_fiber_bounds(b.model);
}

// The wall thickens as the stomach empties; on the mesh it keeps the default's volume (measured -0.07%).
TEST(FillStateMesh, Fill250mLConservingTheWallKeepsItsVolumeOnTheMesh) {
  const Built b = build(with_fill(0.25 * kLitre, {kMeshSize, "stomach.fill_wall=conserve_volume"}));
  expect_fill_state_bounds(b, 0.25 * kLitre);
  EXPECT_NEAR(wall_volume(b.model) / kReference.wall_volume, 1.0, 5e-3);
}
