// gisim::core::Progress to a file (as in a log): numbered phases with durations, step lines
// rate-limited to one per interval unless final, nothing at all when quiet.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "libgeom/core/progress.hpp"

using gisim::core::Progress;

namespace {
int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST(Progress, PhasesAreNumberedTimedAndStepLinesRateLimited) {
  testing::internal::CaptureStderr();
  {
    Progress progress("tool", 2, false);
    progress.begin("first");
    progress.update(1, 4, "step a");
    progress.update(2, 4, "step b");  // within the 10 s interval: dropped
    progress.update(4, 4, "step c", true);
    progress.begin("second");  // ends "first"
    progress.message("note");
    progress.end();
    ASSERT_EQ(progress.timings().size(), 2u);
    EXPECT_EQ(progress.timings()[0].first, "first");
    EXPECT_EQ(progress.timings()[1].first, "second");
    EXPECT_GE(progress.timings()[0].second, 0.0);
    EXPECT_GE(progress.elapsed(), progress.timings()[0].second + progress.timings()[1].second);
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(count(err, "tool [1/2] first ...\n"), 1) << err;
  EXPECT_EQ(count(err, "tool [1/2] first done in "), 1) << err;
  EXPECT_EQ(count(err, "tool [2/2] second done in "), 1) << err;
  EXPECT_EQ(count(err, "step a   25.0%"), 1) << err;
  EXPECT_EQ(count(err, "step b"), 0) << err;
  EXPECT_EQ(count(err, "step c  100.0%  ETA 00:00:00\n"), 1) << err;
  EXPECT_EQ(count(err, "] note\n"), 1) << err;
}

TEST(Progress, QuietPrintsNothingButKeepsTimings) {
  testing::internal::CaptureStderr();
  Progress progress("tool", 1, true);
  progress.begin("only");
  progress.update(1, 2, "half", true);
  progress.message("note");
  progress.end();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(progress.timings().size(), 1u);
}

TEST(Progress, ClockText) {
  EXPECT_EQ(Progress::clock_text(3723.4), "01:02:03");
  EXPECT_EQ(Progress::clock_text(0), "00:00:00");
  EXPECT_EQ(Progress::clock_text(-1), "--:--:--");
  EXPECT_EQ(Progress::clock_text(NAN), "--:--:--");
}
