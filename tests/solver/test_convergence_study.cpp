// The convergence study's Richardson estimate: a quantity that follows f0 + C h^p on three
// unevenly refined grids gives back p and f0; oscillating or non-convergent values claim no order.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "libsolver/analysis/convergence_study.hpp"

using namespace gisim::solver;

namespace {

// Three runs at Example 1's spacings (smoke, demo, standard) with one value f(h) each.
std::vector<StudyRun> grids(const std::function<double(double)>& f) {
  std::vector<StudyRun> runs;
  for (double h : {0.007, 0.005, 0.0025}) {
    StudyRun r;
    r.h_m = h;
    r.values.push_back({"q", "q", f(h)});
    runs.push_back(r);
  }
  return runs;
}

}  // namespace

TEST(ConvergenceStudy, RichardsonRecoversOrderAndLimitOnUnevenRefinement) {
  for (double p : {1.0, 2.0, 3.3}) {
    const auto e = richardson(grids([&](double h) { return 2.0 - 40.0 * std::pow(h, p); }));
    ASSERT_EQ(e.size(), 1u);
    EXPECT_TRUE(e[0].converging) << p;
    EXPECT_NEAR(e[0].order, p, 1e-9) << p;
    EXPECT_NEAR(e[0].extrapolated, 2.0, 1e-9) << p;
    EXPECT_NEAR(e[0].finest_error, 40.0 * std::pow(0.0025, p) / 2.0, 1e-9) << p;
  }
}

TEST(ConvergenceStudy, NoOrderForOscillatingOrDivergingValues) {
  // Differences of opposite sign: oscillating.
  auto e = richardson(grids([](double h) { return h == 0.005 ? 1.2 : 1.0; }));
  EXPECT_FALSE(e[0].converging);
  // The finer step changes more than the coarser one by far (p would be below 0.1).
  e = richardson(grids([](double h) { return h > 0.006 ? 1.0 : (h > 0.004 ? 1.01 : 2.0); }));
  EXPECT_FALSE(e[0].converging);
  // Unchanged values: nothing to extrapolate.
  e = richardson(grids([](double) { return 1.0; }));
  EXPECT_FALSE(e[0].converging);
}

TEST(ConvergenceStudy, RejectsRunsThatAreNotThreeDecreasingGrids) {
  auto g = grids([](double h) { return h; });
  std::swap(g[0], g[1]);
  EXPECT_THROW(richardson(g), std::invalid_argument);
  g.pop_back();
  EXPECT_THROW(richardson(g), std::invalid_argument);
}
