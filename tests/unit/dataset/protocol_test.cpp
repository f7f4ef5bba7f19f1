// The follow-up papers' protocols as split sets: sizes and ranges as each paper's code and
// published lists have them (docs/protocols.md), and the plan JSON that records them.
#include "smplsynth/dataset/protocol.hpp"

#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <set>

#include "smplsynth/core/printable.hpp"
#include "support/test_data.hpp"

namespace smplsynth::dataset {
namespace {

Plan protocol_plan(const std::string& protocol, Preset preset = Preset::kNone) {
  PlanRequest request;
  request.preset = preset;
  request.protocol = protocol;
  return make_plan(request);
}

// Every id of a split's triplets, by role.
struct Coverage {
  std::set<std::int64_t> identities, poses;
};
Coverage coverage_of(const Plan& plan, const SplitPlan& split) {
  Coverage c;
  for (std::int64_t n = 0; n < split.triplets; ++n) {
    const TripletDraw t = draw_triplet(plan, split, n);
    c.identities.insert({t.identity, t.pose_identity});
    c.poses.insert({t.identity_pose, t.pose});
  }
  return c;
}

TEST(Protocols, EachHasItsPapersTrainAndTestSets) {
  struct Expected {
    std::string name, train_ids, train_poses, test, test_ids, test_poses;
    std::int64_t test_triplets;
  };
  const std::vector<Expected> expected{
      {"npt", "0-15", "200-599", "test-unseen", "16-29", "0-199,600-799", 72},
      {"3d-corenet", "0-14", "200-599", "test", "16-29", "600-799", 400},
      {"mapconnet", "0-15", "200-599", "test", "16-29", "600-799", 400},
      {"x-dualnet", "0-14", "200-599", "test", "21-29", "0-199", 400},
      {"ff-ptnet", "0-15", "0-399", "test", "16-29", "400-799", 400},
  };
  for (const Expected& e : expected) {
    const Plan plan = protocol_plan(e.name);
    EXPECT_EQ(plan.protocol, e.name);
    EXPECT_EQ(plan.identities, 30);
    EXPECT_EQ(plan.poses, 800);
    EXPECT_EQ(plan.split("train").identities.to_string(), e.train_ids) << e.name;
    EXPECT_EQ(plan.split("train").poses.to_string(), e.train_poses) << e.name;
    const SplitPlan& test = plan.split(e.test);
    EXPECT_EQ(test.triplets, e.test_triplets) << e.name;
    EXPECT_EQ(test.identities.to_string(), e.test_ids) << e.name;
    EXPECT_EQ(test.poses.to_string(), e.test_poses) << e.name;
  }
}

TEST(Protocols, PublishedListsAreCarriedLineForLine) {
  // 3D-CoreNet's list, which MAPConNet reuses: 400 lines over identities 16-29, poses 601-799
  // (pose 600 never appears), the identity and ground truth always sharing an identity.
  const Plan corenet = protocol_plan("3d-corenet");
  const SplitPlan& test = corenet.split("test");
  EXPECT_EQ(test.list, "3d-corenet-human_test_list");
  const Coverage c = coverage_of(corenet, test);
  EXPECT_EQ(*c.identities.begin(), 16);
  EXPECT_EQ(*c.identities.rbegin(), 29);
  EXPECT_EQ(*c.poses.begin(), 601);
  EXPECT_EQ(*c.poses.rbegin(), 799);
  // Its first line, read independently of the parser: "id29_752.obj id21_779.obj id29_779.obj".
  const TripletDraw first = draw_triplet(corenet, test, 0);
  EXPECT_EQ(first.identity, 29);
  EXPECT_EQ(first.identity_pose, 752);
  EXPECT_EQ(first.pose_identity, 21);
  EXPECT_EQ(first.pose, 779);
  EXPECT_EQ(protocol_plan("mapconnet").split("test").listed, test.listed);
  const Coverage x =
      coverage_of(protocol_plan("x-dualnet"), protocol_plan("x-dualnet").split("test"));
  EXPECT_EQ(*x.identities.begin(), 21);
  EXPECT_EQ(*x.poses.rbegin(), 199);
}

TEST(Protocols, AProtocolOnTheAuthorsStreamsAndItsJsonRoundTrip) {
  const Plan plan = protocol_plan("x-dualnet", Preset::kNptReleased);
  EXPECT_EQ(plan.streams, Streams::kNptReleased);
  const std::string json = plan_json(plan);
  EXPECT_NE(json.find("\"protocol\": \"x-dualnet\""), std::string::npos);
  EXPECT_NE(json.find("\"streams\": \"npt-released\""), std::string::npos);
  EXPECT_NE(json.find("\"sampler\": \"random_pose_straight\""), std::string::npos);
  const Plan back = plan_from_json(json, "manifest.json");
  EXPECT_EQ(plan_json(back), json);
  EXPECT_EQ(back.split("test").listed, plan.split("test").listed);
}

TEST(Protocols, ThePlainNptPresetKeepsItsFirstFormatJson) {
  // Datasets made before protocols existed must keep their plan (and so --resume and verify).
  PlanRequest request;
  request.preset = Preset::kNpt;
  const std::string json = plan_json(make_plan(request));
  EXPECT_EQ(json.find("protocol"), std::string::npos);
  EXPECT_EQ(json.find("streams"), std::string::npos);
  EXPECT_EQ(plan_from_json(json, "m").protocol, "npt");
}

TEST(Protocols, UnknownNamesAndBadListsAreErrors) {
  EXPECT_TRUE(
      testing::throws_error_with([] { protocol_plan("3d-corenett"); },
                                 {"protocol", "unknown protocol", "did you mean '3d-corenet'"}));
  const testing::ScratchDir dir;
  const auto list = dir.path() / "list";
  std::ofstream(list) << "id1_2.obj id3_4.obj id1_4.obj\nid1_2.obj id3_4.obj id3_4.obj\n";
  EXPECT_TRUE(testing::throws_error_with([&] { read_triplet_list(list); },
                                         {"list:2", "ground truth must be the identity"}));
  std::ofstream(list) << "id1_2.obj id3_4.obj\n";
  EXPECT_TRUE(testing::throws_error_with([&] { read_triplet_list(list); },
                                         {"list:1", "expected \"id{a}_{p}.obj"}));
}

// Two triplets written as a list with `line_end`, then `after` at the end of the file.
std::string two_triplet_list(std::string_view line_end, std::string_view after) {
  return "id1_2.obj id3_4.obj id1_4.obj" + std::string(line_end) + "id5_6.obj id7_8.obj id5_8.obj" +
         std::string(line_end) + std::string(after);
}

TEST(Protocols, ListsWithCrlfOrAFinalBlankLineReadAsWithLf) {
  const testing::ScratchDir dir;
  const std::vector<TripletDraw> expected{{1, 2, 3, 4}, {5, 6, 7, 8}};
  for (const std::string& text : {two_triplet_list("\n", ""), two_triplet_list("\r\n", ""),
                                  two_triplet_list("\n", "\n"), two_triplet_list("\r\n", "\r\n")}) {
    testing::write_bytes(dir / "list", text);
    EXPECT_EQ(read_triplet_list(dir / "list"), expected) << printable(text);
  }
}

TEST(Protocols, ABadListLineIsQuotedWithItsControlBytesEscaped) {
  const testing::ScratchDir dir;
  const auto refused = [&](std::string_view text, std::initializer_list<std::string_view> said) {
    testing::write_bytes(dir / "list", text);
    return testing::throws_error_with([&] { read_triplet_list(dir / "list"); }, said);
  };
  // A CR inside a line, which a terminal would not show, and a NUL, which had cut the message.
  EXPECT_TRUE(refused("id1_2.obj id3_4.obj\rid1_4.obj\n",
                      {"list:1", "got \"id1_2.obj id3_4.obj\\rid1_4.obj\""}));
  EXPECT_TRUE(refused(std::string_view("id1_2.obj\0id3_4.obj id1_4.obj\n", 30),
                      {"list:1", "got \"id1_2.obj\\0id3_4.obj id1_4.obj\""}));
  // A blank line between triplets is refused: line k is the list's triplet k.
  EXPECT_TRUE(refused("id1_2.obj id3_4.obj id1_4.obj\n\nid5_6.obj id7_8.obj id5_8.obj\n",
                      {"list:2", "got \"\""}));
}

TEST(Protocols, ATripletListedTwiceNamesBothLines) {
  const testing::ScratchDir dir;
  testing::write_bytes(dir / "list", two_triplet_list("\r\n", "id1_2.obj id3_4.obj id1_4.obj\r\n"));
  EXPECT_TRUE(testing::throws_error_with(
      [&] { read_triplet_list(dir / "list"); },
      {"list:3: repeats line 1 (\"id1_2.obj id3_4.obj id1_4.obj\")", "each triplet once"}));
}

TEST(Protocols, TheAnimalBenchmarkIs3dCorenetsToysAndItsPublishedList) {
  const Plan plan = protocol_plan("", Preset::kSmal);
  EXPECT_EQ(plan.protocol, "3d-corenet-smal");
  EXPECT_EQ(plan.identities, 41);
  EXPECT_EQ(plan.poses, 600);
  // data/animal_data.py's id_num, typed from its source; its 11,600 train entries.
  EXPECT_EQ(plan.split("train").identities.to_string(), "0-15,21,23-24,26-31,34-35,38-39");
  EXPECT_EQ(plan.split("train").poses.to_string(), "0-399");
  EXPECT_EQ(plan.split("train").triplets, 11600);
  const SplitPlan& test = plan.split("test");
  EXPECT_EQ(test.triplets, 400);
  // The list's first line, read independently: "toy_40_540.ply toy_20_503.ply toy_40_503.ply".
  const TripletDraw first = draw_triplet(plan, test, 0);
  EXPECT_EQ((std::array<std::int64_t, 4>{first.identity, first.identity_pose, first.pose_identity,
                                         first.pose}),
            (std::array<std::int64_t, 4>{40, 540, 20, 503}));
  const Coverage c = coverage_of(plan, test);
  EXPECT_EQ(c.identities,
            (std::set<std::int64_t>{16, 17, 18, 19, 20, 22, 25, 32, 33, 36, 37, 40}));
  EXPECT_GE(*c.poses.begin(), 400);
  EXPECT_LE(*c.poses.rbegin(), 599);
  // The protocol alone implies the preset; a human protocol on the animals is refused.
  EXPECT_EQ(protocol_plan("3d-corenet-smal").preset, Preset::kSmal);
  EXPECT_TRUE(testing::throws_error_with([] { protocol_plan("3d-corenet", Preset::kSmal); },
                                         {"protocol", "'3d-corenet' splits the humans"}));
  const Plan back = plan_from_json(plan_json(plan), "manifest.json");
  EXPECT_EQ(plan_json(back), plan_json(plan));
}

}  // namespace
}  // namespace smplsynth::dataset
