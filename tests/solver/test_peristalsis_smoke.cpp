// Example 1 end to end at the smoke preset (pipelines/peristalsis.mk, PRESET=smoke: 8 mm
// mesh, h = 7 mm): the summary.json that `gisim report` wrote for the run the
// peristalsis_smoke_run fixture made. The paper's observations (section 4.1):
//  1. the contraction travels plane by plane in step with Table 2;
//  2. the mean axial velocity at the contracting ring points back toward the fundus;
//  3. the pylorus is not fully closed: a small volume leaves, and it accounts for the cavity's
//     volume loss (the 2% balance needs a finer grid: the pyloric canal is ~2 cells wide here;
//     StructureRun.ActivatedTubeRunsWritesEverythingAndRestartsBitForBit asserts it at 3.3
//     cells per radius);
//  4. nothing unphysical.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

namespace {

nlohmann::json summary() {
  std::ifstream in(std::string(GISIM_PERISTALSIS_SMOKE) + "/summary.json");
  EXPECT_TRUE(in.good()) << "no summary.json: did the peristalsis_smoke_run fixture run?";
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(PeristalsisSmoke, ContractionTravelsInStepWithTheSchedule) {
  const auto t = summary().at("contraction_travels");
  RecordProperty("timed_planes", t.at("timed_planes").get<int>());
  RecordProperty("max_abs_lag_s", std::to_string(t.at("max_abs_lag_s").get<double>()));
  EXPECT_TRUE(t.at("pass").get<bool>());
  EXPECT_GE(t.at("timed_planes").get<int>(), 5);  // planes 6-11 narrow by 10-38% at this grid
  // The ring visits the Gaussian planes in order, body to pylorus.
  int previous = 0;
  for (const auto& r : t.at("ring")) {
    EXPECT_GT(r.at("plane").get<int>(), previous);
    previous = r.at("plane").get<int>();
  }
}

TEST(PeristalsisSmoke, RetrogradeJetAtTheContractingRing) {
  const auto j = summary().at("retrograde_jet");
  RecordProperty("peak_retrograde_speed_m_s", std::to_string(j.at("peak_retrograde_speed_m_s").get<double>()));
  EXPECT_TRUE(j.at("pass").get<bool>());
  EXPECT_GT(j.at("peak_retrograde_speed_m_s").get<double>(), 0.005);  // cm/s jets, not noise
  EXPECT_GT(j.at("retrograde_row_fraction").get<double>(), 0.5);      // during most of the wave
}

TEST(PeristalsisSmoke, PylorusLetsASmallVolumeOutThatAccountsForTheCavityLoss) {
  const auto o = summary().at("pylorus_open");
  const double outflow = o.at("outflow_m3").get<double>(), dV = o.at("volume_change_m3").get<double>();
  RecordProperty("outflow_fraction_of_initial_volume",
                 std::to_string(o.at("outflow_fraction_of_initial_volume").get<double>()));
  RecordProperty("balance_error_relative", std::to_string(o.at("balance_error_relative").get<double>()));
  EXPECT_GT(outflow, 0);
  EXPECT_LT(o.at("outflow_fraction_of_initial_volume").get<double>(), 0.01);  // "a small amount"
  EXPECT_LT(dV, 0);
  // The outflow explains most of the loss: a cap flux of the wrong sign or a missing cap
  // would leave an error of at least the outflow itself.
  EXPECT_LT(std::abs(dV + outflow), 0.5 * outflow);
}

TEST(PeristalsisSmoke, NothingUnphysical) {
  const auto p = summary().at("nothing_unphysical");
  EXPECT_TRUE(p.at("pass").get<bool>());
  EXPECT_EQ(p.at("rows_with_inverted_elements").get<int>(), 0);
  EXPECT_GT(p.at("min_det_F").get<double>(), 0.5);
  // Bounded energy: the wave ends with the wall relaxing, so the final total energy is well
  // below its peak.
  EXPECT_LT(p.at("final_total_energy_J").get<double>(), 0.5 * p.at("max_total_energy_J").get<double>());
}
