// Activation schedule (paper section 4.1, Table 2): the shipped table reproduces Table 2, the
// Gaussian law peaks at t_avg with r_max and is continuous, the pylorus ramps smoothly and is
// held from t = 1 s, explicit ramps interpolate linearly, and bad tables are rejected.
#include <gtest/gtest.h>

#include <cmath>

#include "libsolver/activation/activation_schedule.hpp"

using namespace gisim;
using namespace gisim::solver;

namespace {

ActivationSchedule table2() {
  return ActivationSchedule::load(std::string(GISIM_DATA_DIR) + "/activation_table2.json");
}
ActivationSchedule table2_literal() {
  return ActivationSchedule::load(std::string(GISIM_DATA_DIR) + "/activation_table2_literal.json");
}

// Table 2 of the paper: plane, t_a, t_b, r_max for the travelling wave.
const double kTable2[8][4] = {{4, 1.0, 1.5, 0.2}, {5, 1.25, 1.75, 0.3}, {6, 1.5, 2.0, 0.4},  {7, 1.75, 2.25, 0.5},
                              {8, 2.0, 2.5, 0.5}, {9, 2.25, 2.75, 0.5}, {10, 2.5, 3.0, 0.5}, {11, 2.75, 3.25, 0.5}};

void expect_table2_pylorus_and_inactive_planes(const ActivationSchedule& s) {
  for (int plane : {1, 2, 3, 13, 14}) {
    for (double t : {0.0, 1.0, 2.0, 5.0}) EXPECT_EQ(s.rest_length(plane, t), 1.0) << "plane " << plane;
  }
  // Plane 12, the pylorus: zero at t = 0, permanently r_max = 0.2 from t = 1.0 s.
  EXPECT_EQ(s.contraction(12, 0.0), 0.0);
  EXPECT_NEAR(s.contraction(12, 0.5), 0.1, 1e-15);  // smoothstep midpoint
  for (double t : {1.0, 1.5, 3.0, 100.0}) EXPECT_NEAR(s.contraction(12, t), 0.2, 1e-15);
  EXPECT_NEAR(s.rest_length(12, 2.0), 0.8, 1e-15);
}

}  // namespace

TEST(Activation, ShippedTableIsTable2InTheWindowReading) {
  const ActivationSchedule s = table2();
  EXPECT_EQ(s.width().reading, GaussianReading::Window);
  // r(t_a) = 0.01 r_max: sigma = 1 / (2 sqrt(2 ln 100)).
  EXPECT_NEAR(s.sigma(), 0.164753, 1e-6);
  for (const auto& r : kTable2) {
    const int plane = static_cast<int>(r[0]);
    const double t_avg = 0.5 * (r[1] + r[2]);
    EXPECT_NEAR(s.contraction(plane, t_avg), r[3], 1e-15) << "plane " << plane;
    EXPECT_NEAR(s.rest_length(plane, t_avg), 1 - r[3], 1e-15);
    // The prose: the contraction lives inside [t_a, t_b], 1% of r_max at its ends, less outside.
    EXPECT_NEAR(s.contraction(plane, r[1]), 0.01 * r[3], 1e-14);
    EXPECT_NEAR(s.contraction(plane, r[2]), 0.01 * r[3], 1e-14);
    for (double outside : {r[1] - 1e-3, r[1] - 0.5, r[2] + 1e-3, r[2] + 0.5, 0.0, 10.0})
      EXPECT_LT(s.contraction(plane, outside), 0.01 * r[3]) << "plane " << plane << " t " << outside;
    // Every plane is back within 1% of lambda = 1 once its window has closed.
    EXPECT_LT(1 - s.rest_length(plane, r[2]), 0.01);
    EXPECT_LT(s.contraction(plane, t_avg + 1e-3), r[3]);
    EXPECT_LT(s.contraction(plane, t_avg - 1e-3), r[3]);
  }
  // At t = 0 no wave plane is contracted (the literal reading has plane 4 at lambda 0.991).
  for (const auto& r : kTable2) EXPECT_LT(s.contraction(static_cast<int>(r[0]), 0.0), 1e-12);
  expect_table2_pylorus_and_inactive_planes(s);
}

TEST(Activation, LiteralReadingIsThePaperFormulaWithSigmaOne) {
  const ActivationSchedule s = table2_literal();
  EXPECT_EQ(s.width().reading, GaussianReading::Literal);
  EXPECT_EQ(s.sigma(), 1.0);
  for (const auto& r : kTable2) {
    const int plane = static_cast<int>(r[0]);
    const double t_avg = 0.5 * (r[1] + r[2]);
    EXPECT_NEAR(s.contraction(plane, t_avg), r[3], 1e-15) << "plane " << plane;
    // At t_a and t_b with sigma = 1: r_max exp(-1/8) = 0.88 r_max; 0.5 s before t_a, 0.32 r_max.
    EXPECT_NEAR(s.contraction(plane, r[1]), r[3] * std::exp(-0.125), 1e-14);
    EXPECT_NEAR(s.contraction(plane, r[2]), r[3] * std::exp(-0.125), 1e-14);
    EXPECT_NEAR(s.contraction(plane, r[1] - 0.5), r[3] * std::exp(-1.125), 1e-14);
    EXPECT_LT(s.contraction(plane, t_avg + 2.0), 1e-3 * r[3]);
  }
  EXPECT_NEAR(s.rest_length(4, 0.0), 1 - 0.2 * std::exp(-3.125), 1e-15);  // 0.991: contracting before t_a
  expect_table2_pylorus_and_inactive_planes(s);
}

TEST(Activation, RestLengthRateIsTheTimeDerivative) {
  // Central differences of lambda(t) against the analytic rate, both readings, every law; away
  // from the kinks of the ramp and the ends of the smoothstep the error is O(dt^2).
  PlaneActivation ramp;
  ramp.plane = 20;
  ramp.law = ActivationLaw::Ramp;
  ramp.times = {1.0, 2.0, 4.0};
  ramp.lambda = {0.6, 1.0, 1.2};
  std::vector<PlaneActivation> planes = table2().planes();
  planes.push_back(ramp);
  for (const GaussianWidth& w : {GaussianWidth::window(0.01), GaussianWidth::literal(1.0)}) {
    const ActivationSchedule s(planes, w);
    const double d = 1e-6;
    double worst = 0;
    for (int plane : {20, 4, 7, 11, 12})
      for (double t = 0.013; t < 5; t += 0.0517) {
        const double fd = (s.rest_length(plane, t + d) - s.rest_length(plane, t - d)) / (2 * d);
        worst = std::max(worst, std::abs(fd - s.rest_length_rate(plane, t)));
      }
    EXPECT_LT(worst, 1e-7) << to_string(w.reading);
  }
}

TEST(Activation, EveryLawIsContinuousInTime) {
  // Lipschitz bound of the Gaussian: r_max / ((t_b - t_a) sigma) e^{-1/2}, 3.68 /s for the window
  // reading (sigma 0.1648) and 0.61 /s for the literal one; smoothstep: 1.5 r_max / (t_hold - t_a)
  // = 0.3 /s. A jump anywhere would exceed dt * bound.
  const double dt = 1e-5;
  for (const auto& [s, bound] : {std::pair{table2(), 3.7}, std::pair{table2_literal(), 0.62}})
    for (int plane = 1; plane <= 14; ++plane) {
      double worst = 0;
      for (double t = -1.0; t < 6.0; t += dt)
        worst = std::max(worst, std::abs(s.rest_length(plane, t + dt) - s.rest_length(plane, t)));
      EXPECT_LT(worst, bound * dt) << "plane " << plane;
    }
}

TEST(Activation, RampAndElementRestLengths) {
  PlaneActivation ramp;
  ramp.plane = 3;
  ramp.law = ActivationLaw::Ramp;
  ramp.times = {1.0, 2.0, 4.0};
  ramp.lambda = {0.6, 1.0, 1.2};
  PlaneActivation g;
  g.plane = 5;
  g.law = ActivationLaw::Gaussian;
  g.t_a = 0, g.t_b = 1, g.r_max = 0.4;
  const ActivationSchedule s({ramp, g}, GaussianWidth::literal(2.0));
  EXPECT_DOUBLE_EQ(s.rest_length(3, 0.0), 0.6);
  EXPECT_DOUBLE_EQ(s.rest_length(3, 1.5), 0.8);
  EXPECT_DOUBLE_EQ(s.rest_length(3, 3.0), 1.1);
  EXPECT_DOUBLE_EQ(s.rest_length(3, 9.0), 1.2);
  EXPECT_NEAR(s.contraction(3, 1.5), 0.2, 1e-15);
  // sigma = 2: r(t_b) = r_max exp(-1/32).
  EXPECT_NEAR(s.contraction(5, 1.0), 0.4 * std::exp(-1.0 / 32), 1e-15);
  Eigen::VectorXi planes(4);
  planes << 0, 3, 5, 7;
  Eigen::VectorXd lambda;
  s.element_rest_lengths(planes, 1.5, lambda);
  EXPECT_DOUBLE_EQ(lambda(0), 1.0);
  EXPECT_DOUBLE_EQ(lambda(1), 0.8);
  EXPECT_DOUBLE_EQ(lambda(2), 1 - s.contraction(5, 1.5));
  EXPECT_DOUBLE_EQ(lambda(3), 1.0);
}

TEST(Activation, RejectsBadTables) {
  auto parse = [](const char* text) {
    const nlohmann::json j = nlohmann::json::parse(text);
    return ActivationSchedule::from_json(core::JsonReader(j, "a.json"));
  };
  EXPECT_NO_THROW(parse(R"({"format": "gisim-activation", "planes": [{"plane": 2, "law": "inactive"}]})"));
  const char* bad[] = {
      R"({"format": "gisim-activation", "planes": [{"plane": 2, "law": "inactive", "r_max": 0.1}]})",
      R"({"format": "gisim-activation", "planes": [{"plane": 2, "law": "gaussian", "t_a": 1, "t_b": 1, "r_max": 0.1}]})",
      R"({"format": "gisim-activation", "planes": [{"plane": 2, "law": "gaussian", "t_a": 0, "t_b": 1, "r_max": 1.0}]})",
      R"({"format": "gisim-activation", "planes": [{"plane": 2, "law": "pulse"}]})",
      R"({"format": "gisim-activation", "planes": [{"plane": 2, "law": "inactive"}, {"plane": 2, "law": "inactive"}]})",
      R"({"format": "gisim-activation", "planes": [{"plane": 2, "law": "ramp", "times": [0, 0], "lambda": [1, 1]}]})",
      R"({"format": "gisim-activation", "planes": [{"plane": 2, "law": "ramp", "times": [0, 1], "lambda": [1]}]})",
      R"({"format": "gisim-activation", "planes": [{"plane": 99, "law": "inactive"}]})",
      R"({"format": "other", "planes": []})",
      R"({"format": "gisim-activation", "reading": "window", "sigma": 1, "planes": []})",
      R"({"format": "gisim-activation", "reading": "literal", "edge_fraction": 0.01, "planes": []})",
      R"({"format": "gisim-activation", "reading": "window", "edge_fraction": 0.6, "planes": []})",
      R"({"format": "gisim-activation", "reading": "prose", "planes": []})",
      R"({"format": "gisim-activation", "planes": [], "extra": 1})"};
  for (const char* text : bad) {
    try {
      parse(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("a.json: ", 0), 0u) << e.what();
    }
  }
}
