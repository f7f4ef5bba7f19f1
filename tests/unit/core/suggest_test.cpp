// Tests for smplsynth/core/suggest.hpp: edit distance and "did you mean".
#include "smplsynth/core/suggest.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "smplsynth/core/named_values.hpp"
#include "support/test_data.hpp"

namespace smplsynth {
namespace {

using testing::throws_error_with;

TEST(EditDistance, KnownValues) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // the textbook example
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
  EXPECT_EQ(edit_distance("frward", "forward"), 1u);  // one insertion
  EXPECT_EQ(edit_distance("forwad", "forward"), 1u);
  EXPECT_EQ(edit_distance("ab", "ba"), 2u);  // a transposition is two edits, not one
  EXPECT_EQ(edit_distance("intention", "execution"), 5u);
}

TEST(EditDistance, IsSymmetric) {
  const std::vector<std::string> words = {"", "a", "pose", "poses", "betas", "transl", "body_pose"};
  for (const std::string& a : words)
    for (const std::string& b : words)
      EXPECT_EQ(edit_distance(a, b), edit_distance(b, a)) << a << " / " << b;
}

TEST(ClosestMatch, FindsTheIntendedSubcommand) {
  const std::vector<std::string> commands = {"model-info", "model-convert", "forward", "bench-lbs"};
  EXPECT_EQ(closest_match("frward", commands), std::optional<std::string>("forward"));
  EXPECT_EQ(closest_match("forwrad", commands), std::optional<std::string>("forward"));
  EXPECT_EQ(closest_match("model-inf", commands), std::optional<std::string>("model-info"));
  EXPECT_EQ(closest_match("forward", commands), std::optional<std::string>("forward"));
}

TEST(ClosestMatch, NoMatchForUnrelatedWords) {
  const std::vector<std::string> commands = {"model-info", "model-convert", "forward", "bench-lbs"};
  EXPECT_EQ(closest_match("xyzzy", commands), std::nullopt);
  EXPECT_EQ(closest_match("render", commands), std::nullopt);
  EXPECT_EQ(closest_match("", commands), std::nullopt);
  EXPECT_EQ(closest_match("forward", std::vector<std::string>{}), std::nullopt);
}

TEST(ClosestMatch, BudgetIsAThirdOfTheWordAndAtLeastOne) {
  const std::vector<std::string> joints = {"head", "neck", "spine1"};
  // "hed": 3 letters → budget 1; one edit from "head".
  EXPECT_EQ(closest_match("hed", joints), std::optional<std::string>("head"));
  // "hx": 2 letters → budget still 1, but "head" is 3 edits away.
  EXPECT_EQ(closest_match("hx", joints), std::nullopt);
  // "spn": budget 1, but "spine1" is 3 edits away.
  EXPECT_EQ(closest_match("spn", joints), std::nullopt);
  // "spinee" (6 letters, budget 2): 2 edits from "spine1".
  EXPECT_EQ(closest_match("spinee", joints), std::optional<std::string>("spine1"));
}

TEST(ClosestMatch, TiesGoToTheEarliestCandidate) {
  const std::vector<std::string> candidates = {"cat", "bat", "hat"};
  EXPECT_EQ(closest_match("mat", candidates), std::optional<std::string>("cat"));
  const std::vector<std::string> reversed = {"hat", "bat", "cat"};
  EXPECT_EQ(closest_match("mat", reversed), std::optional<std::string>("hat"));
}

// Every lookup words an unknown name the same way (the lookups' own tests check that they use it).
TEST(UnknownName, OneWordingForEveryLookup) {
  const std::vector<std::string> splits = {"train", "test-seen", "test-unseen"};
  EXPECT_EQ(unknown_name("split", "trin", splits),
            "unknown split 'trin'; expected train, test-seen or test-unseen; did you mean 'train'?");
  EXPECT_EQ(unknown_name("split", "xyzzy", splits),
            "unknown split 'xyzzy'; expected train, test-seen or test-unseen");
  const std::vector<std::string> one = {"h5"};
  EXPECT_EQ(unknown_name("layout", "h55", one), "unknown layout 'h55'; expected h5; did you mean 'h5'?");
  // An enum's unnamed "none" is a valid value but not listed.
  const std::vector<std::string> presets = {"", "npt", "npt-released"};
  EXPECT_EQ(unknown_name("value", "nptt", presets),
            "unknown value 'nptt'; expected npt or npt-released; did you mean 'npt'?");
  EXPECT_EQ(did_you_mean("trin", splits), "did you mean 'train'?");
  EXPECT_EQ(did_you_mean("xyzzy", splits), "");
  EXPECT_TRUE(throws_error_with([&] { fail_unknown_name("--layout", "h55", one); },
                                {"--layout: unknown value 'h55'; expected h5; did you mean 'h5'?"}));
}

}  // namespace
}  // namespace smplsynth
