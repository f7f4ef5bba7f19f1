// Anatomical limits (Rajagopal et al. 2016, on SMPL's axes).
#include "smplsynth/ranges/anatomy.hpp"

#include <gtest/gtest.h>


#include "smplsynth/ranges/table_file.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

using smplsynth::testing::kDegree;

TEST(RangeAnatomy, LimitsCoverKneesElbowsHipsShouldersAndSpine) {
  EXPECT_EQ(anatomical_limits().size(), 25u);
  const auto knee = anatomical_limit({4, 0});
  ASSERT_TRUE(knee.has_value());
  EXPECT_NEAR(knee->range.lo, 0.0, 1e-12);
  EXPECT_NEAR(knee->range.hi, 120 * kDegree, 1e-12);
  // Elbow flexion is −y on the left arm and +y on the right (Table 5's signs).
  EXPECT_NEAR(anatomical_limit({18, 1})->range.lo, -150 * kDegree, 1e-12);
  EXPECT_NEAR(anatomical_limit({19, 1})->range.hi, 150 * kDegree, 1e-12);
  // Hip flexion is −x; abduction is +z on the left leg, −z on the right.
  EXPECT_NEAR(anatomical_limit({1, 0})->range.lo, -120 * kDegree, 1e-12);
  EXPECT_NEAR(anatomical_limit({1, 2})->range.hi, 50 * kDegree, 1e-12);
  EXPECT_NEAR(anatomical_limit({2, 2})->range.lo, -50 * kDegree, 1e-12);
  EXPECT_FALSE(anatomical_limit({0, 0}).has_value());   // pelvis: global orientation
  EXPECT_FALSE(anatomical_limit({20, 0}).has_value());  // wrists: not limited here
}

TEST(RangeAnatomy, EveryLimitContainsTheRestPose) {
  // Unlisted joints are fixed at 0 and must never be flagged.
  for (const AnatomicalLimit& l : anatomical_limits()) {
    EXPECT_LE(l.range.lo, 0.0) << l.source;
    EXPECT_GE(l.range.hi, 0.0) << l.source;
  }
  EXPECT_TRUE(check_anatomy(RangeTable{}).empty());
}

TEST(RangeAnatomy, ShippedTablesAreAnatomicallyPlausible) {
  for (const char* name : {"npt-paper.toml", "npt-code.toml", "npt-code-straight.toml"})
    EXPECT_TRUE(
        check_anatomy(load_table(smplsynth::testing::data_path("../../ranges") / name)).empty())
        << name;
}

TEST(RangeAnatomy, FlagsAKneeBendingBackwards) {
  RangeTable table;
  table.bounds[5][0] = {-10 * kDegree, 90 * kDegree};
  const auto v = check_anatomy(table);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].component, (Component{5, 0}));
  EXPECT_EQ(v[0].message,
            "right_knee.x: [-10, 90]° leaves the anatomical range [0, 120]° (Rajagopal et al. "
            "2016, knee_angle_r [0, 120])");
}

}  // namespace
}  // namespace smplsynth::ranges
