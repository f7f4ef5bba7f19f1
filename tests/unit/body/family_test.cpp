#include "smplsynth/body/family.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace smplsynth::body {
namespace {

std::vector<int> parents_of(ModelFamily family) {
  const auto parents = family_layout(family).parents;
  return {parents.begin(), parents.end()};
}

// The parents as other implementations list them (smplx's tests and loaders, SMALify, the
// kintree_table of the files as printed by their users), typed in here, not derived.
TEST(ModelFamily, TreesMatchThePublishedKintreeTables) {
  EXPECT_EQ(parents_of(ModelFamily::kSmpl),
            (std::vector<int>{-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17,
                              18, 19, 20, 21}));
  EXPECT_EQ(parents_of(ModelFamily::kSmplh),
            (std::vector<int>{-1, 0,  0,  0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  9,  9,  12, 13, 14,
                              16, 17, 18, 19, 20, 22, 23, 20, 25, 26, 20, 28, 29, 20, 31, 32, 20, 34,
                              35, 21, 37, 38, 21, 40, 41, 21, 43, 44, 21, 46, 47, 21, 49, 50}));
  EXPECT_EQ(parents_of(ModelFamily::kSmplx),
            (std::vector<int>{-1, 0,  0,  0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  9,
                              9,  12, 13, 14, 16, 17, 18, 19, 15, 15, 15, 20, 25, 26,
                              20, 28, 29, 20, 31, 32, 20, 34, 35, 20, 37, 38, 21, 40,
                              41, 21, 43, 44, 21, 46, 47, 21, 49, 50, 21, 52, 53}));
  EXPECT_EQ(parents_of(ModelFamily::kMano),
            (std::vector<int>{-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14}));
  EXPECT_EQ(parents_of(ModelFamily::kSmal),
            (std::vector<int>{-1, 0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  6,  11, 12, 13, 6, 15,
                              0,  17, 18, 19, 0,  21, 22, 23, 0,  25, 26, 27, 28, 29, 30, 16}));
}

TEST(ModelFamily, JointNamesFollowSmplxAndSmalify) {
  const FamilyLayout& smplx = family_layout(ModelFamily::kSmplx);
  ASSERT_EQ(smplx.joint_names.size(), 55u);
  EXPECT_EQ(smplx.joint_names[22], "jaw");
  EXPECT_EQ(smplx.joint_names[25], "left_index1");
  EXPECT_EQ(smplx.joint_names[39], "left_thumb3");
  EXPECT_EQ(smplx.joint_names[54], "right_thumb3");
  EXPECT_EQ(family_layout(ModelFamily::kSmplh).joint_names[37], "right_index1");
  EXPECT_EQ(family_layout(ModelFamily::kSmpl).joint_names[23], "right_hand");
  EXPECT_EQ(family_layout(ModelFamily::kMano).joint_names[13], "thumb1");
  EXPECT_EQ(family_layout(ModelFamily::kSmal).joint_names[32], "Mouth");
}

TEST(ModelFamily, TheTreeNamesTheFamily) {
  for (const FamilyLayout& layout : family_layouts()) {
    EXPECT_EQ(family_of_tree(layout.parents), layout.family) << layout.title;
    EXPECT_EQ(static_cast<int>(layout.joint_names.size()), layout.joints);
  }
  EXPECT_EQ(family_of_tree(std::vector<int>{-1, 0, 1}), std::nullopt);
}

}  // namespace
}  // namespace smplsynth::body
