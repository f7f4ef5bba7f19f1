// The NPT authors' betas and poses, from the shipped npt-code tables, against a Python re-run of
// their generator (tests/data/npt_streams.npz, tools/fixtures/make_stream_fixtures.py).
#include "smplsynth/ranges/released_sampler.hpp"

#include <gtest/gtest.h>

#include "smplsynth/io/npz.hpp"
#include "smplsynth/ranges/table_file.hpp"
#include "support/test_data.hpp"

namespace smplsynth::ranges {
namespace {

template <class T>
std::vector<T> released_fixture(const std::string& key) {
  static const io::NpzArrays arrays = io::read_npz(testing::data_path("npt_streams.npz"));
  return io::to_c_order<T>(arrays.at(key), key);
}

TEST(ReleasedSampler, PosesOnBothSidesOf400AreTheAuthorsBitForBit) {
  const ReleasedSampler main_table(load_table("npt-code"));
  const ReleasedSampler straight(load_table("npt-code-straight"));
  const auto ids = released_fixture<std::int64_t>("pose_ids");
  const auto poses = released_fixture<double>("released_poses");
  for (std::size_t n = 0; n < ids.size(); ++n) {
    std::array<double, body::kSmplPoseSize> pose{};
    (ids[n] < 400 ? main_table : straight).pose(static_cast<std::uint64_t>(ids[n]), pose);
    for (int c = 0; c < body::kSmplPoseSize; ++c)
      ASSERT_EQ(pose[c], poses[n * body::kSmplPoseSize + c])
          << "pose " << ids[n] << ", component " << c;
  }
}

TEST(ReleasedSampler, BetasAreTheAuthorsBitForBit) {
  const ReleasedSampler sampler(load_table("npt-code"));
  const auto identities = released_fixture<std::int64_t>("identities");
  const auto betas = released_fixture<double>("released_betas");
  for (std::size_t n = 0; n < identities.size(); ++n) {
    std::array<double, 10> values{};
    sampler.betas(static_cast<std::uint64_t>(identities[n]), values);
    for (int k = 0; k < 10; ++k)
      ASSERT_EQ(values[k], betas[n * 10 + k]) << "identity " << identities[n] << ", beta " << k;
  }
}

TEST(ReleasedSampler, TiesGiveEveryMemberOneValueAndTheFeetStayZero) {
  const ReleasedSampler sampler(load_table("npt-code"));
  std::array<double, body::kSmplPoseSize> pose{};
  sampler.pose(17, pose);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(pose[3 * 9 + c], pose[3 * 9]);    // spine3: one draw for all of the spine
    EXPECT_EQ(pose[3 * 3 + c], pose[3 * 9]);    // spine1
    EXPECT_EQ(pose[3 * 12 + c], pose[3 * 15]);  // neck = head
    EXPECT_EQ(pose[3 * 10 + c], 0.0);
    EXPECT_EQ(pose[3 * 11 + c], 0.0);
  }
  EXPECT_EQ(pose[3 * 13 + 1], pose[3 * 16 + 1]);  // left collar y = left shoulder y
  EXPECT_LE(std::abs(pose[3 * 9]), testing::kDegree);
}

TEST(ReleasedSampler, TablesTheAuthorsCodeCannotDrawAreRefused) {
  const std::string varied_foot = R"(name = "t"
units = "degrees"
representation = "axis-angle"
[joints.left_foot]
x = [-5, 5]
)";
  EXPECT_TRUE(
      testing::throws_error_with([&] { ReleasedSampler{parse_table(varied_foot, "t.toml")}; },
                                 {"left_foot", "never assigns"}));
  const std::string radians = R"(name = "r"
units = "radians"
representation = "axis-angle"
)";
  EXPECT_TRUE(testing::throws_error_with([&] { ReleasedSampler{parse_table(radians, "r.toml")}; },
                                         {"r", "in degrees"}));
}

}  // namespace
}  // namespace smplsynth::ranges
