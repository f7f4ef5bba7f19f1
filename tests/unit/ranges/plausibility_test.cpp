// Tests for smplsynth/ranges/plausibility.hpp on the default body.
#include "smplsynth/ranges/plausibility.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "smplsynth/body/default_body.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/ranges/table_file.hpp"
#include "support/range_bounds.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

using smplsynth::testing::degrees;
using smplsynth::testing::kDegree;

const body::Model& default_model() {
  static const body::Model model = body::load_default_model();
  return model;
}

// Table 5 of the NPT supplementary, as shipped (table_file_test checks it against the seed).
RangeTable table5() {
  return load_table(smplsynth::testing::data_path("../../ranges") / "npt-paper.toml");
}

TEST(Plausibility, Table5OnTheDefaultBodyGivesSaneNumbers) {
  const RangeTable table = table5();
  default_model();  // loaded before the clock starts
  const auto start = std::chrono::steady_clock::now();
  const PlausibilityReport report = check_plausibility(table, default_model(), 20, 7);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("check_plausibility: %.1f ms per pose (%d threads)\n", 1e3 * seconds / 20,
              thread_count());
  EXPECT_EQ(report.samples, 20);
  EXPECT_GE(report.self_intersecting, 0);
  EXPECT_LE(report.self_intersecting, 20);
  for (int j = 0; j < 24; ++j)
    for (int a = 0; a < 3; ++a) {
      const Bound b = table.bounds[j][a];
      EXPECT_GE(report.low[j][a], b.lo - 1e-7) << j << " " << a;
      EXPECT_LE(report.high[j][a], b.hi + 1e-7) << j << " " << a;
      EXPECT_LE(report.low[j][a], report.high[j][a]);
      if (!b.fixed()) {
        EXPECT_LT(report.low[j][a], report.high[j][a]) << j << " " << a;
      }
    }
  // The feet stay about 0.95 m below the pelvis; bent knees and hips lift the lowest point.
  EXPECT_LE(report.lowest_min, report.lowest_mean);
  EXPECT_LE(report.lowest_mean, report.lowest_max);
  EXPECT_GT(report.lowest_min, -1.1);
  EXPECT_LT(report.lowest_max, -0.3);
  const std::string text = format_report(report);
  EXPECT_NE(text.find("self-intersecting:"), std::string::npos) << text;
  EXPECT_NE(text.find("lowest vertex y:"), std::string::npos) << text;
  EXPECT_NE(text.find("left_knee"), std::string::npos) << text;
  std::printf("%s", text.c_str());
}

TEST(Plausibility, TheRestPoseStandsAndDoesNotIntersect) {
  RangeTable rest;  // nothing listed: every component fixed at 0
  const PlausibilityReport report = check_plausibility(rest, default_model(), 3, 1);
  EXPECT_EQ(report.self_intersecting, 0);
  EXPECT_NEAR(report.lowest_mean, -0.95, 0.1);
  EXPECT_EQ(report.lowest_min, report.lowest_max);
  EXPECT_TRUE(report.intersecting_examples.empty());
  EXPECT_EQ(format_report(report).find("left_knee"), std::string::npos);  // only joints that move
}

TEST(Plausibility, CrossedLegsIntersect) {
  RangeTable crossed;
  crossed.listed[1] = crossed.listed[2] = true;
  crossed.bounds[1][2] = degrees(-30, -25);  // left leg swings towards the right
  crossed.bounds[2][2] = degrees(25, 30);    // and the right leg towards the left
  const PlausibilityReport report = check_plausibility(crossed, default_model(), 4, 1);
  EXPECT_EQ(report.self_intersecting, 4);
  EXPECT_EQ(report.intersecting_examples, (std::vector<int>{0, 1, 2, 3}));
}

TEST(Plausibility, AParentAndItsChildMayTouch) {
  // Knees bent to 150° press calf into thigh on the default body (left_knee against its parent
  // left_hip; counted without the parent/child filter): not a self-intersection. At 160° the
  // ankles reach the thighs, which counts.
  RangeTable bent;
  bent.listed[4] = bent.listed[5] = true;
  bent.bounds[4][0] = bent.bounds[5][0] = degrees(149, 151);
  const PlausibilityReport report = check_plausibility(bent, default_model(), 2, 1);
  EXPECT_EQ(report.self_intersecting, 0);
  EXPECT_GT(report.lowest_mean, -0.9);  // the feet are lifted
}

TEST(Plausibility, DoesNotDependOnTheThreadCount) {
  set_thread_count(1);
  const PlausibilityReport one = check_plausibility(table5(), default_model(), 6, 3);
  set_thread_count(2);
  const PlausibilityReport two = check_plausibility(table5(), default_model(), 6, 3);
  set_thread_count(0);
  EXPECT_EQ(format_report(one), format_report(two));
  EXPECT_EQ(one.lowest_mean, two.lowest_mean);
}

TEST(Plausibility, RejectsBadArguments) {
  EXPECT_TRUE(smplsynth::testing::throws_error_with(
      [] { check_plausibility(table5(), default_model(), 0, 1); }, {"samples", "got 0"}));
}

}  // namespace
}  // namespace smplsynth::ranges
