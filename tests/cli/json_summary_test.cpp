// The --json summaries of generate and transfer are JSON whatever the paths hold: quotes,
// backslashes, spaces and non-ASCII letters come back unchanged when the line is parsed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/run_smplsynth.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::ScratchDir;
using smplsynth::testing::transfer_fixture;

nlohmann::json parsed(const Result& r) {
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line: " << r.out;
  return nlohmann::json::parse(r.out);  // throws (fails the test) on invalid JSON
}

TEST(JsonSummary, PathsWithQuotesBackslashesSpacesAndNonAsciiParseBack) {
  ScratchDir dir;
  const std::string data = (dir / "da\"ta \\ sé 数据").string();
  const nlohmann::json made =
      parsed(smplsynth({"generate", "--out", data, "--identities", "3", "--poses", "4",
                        "--triplets", "4", "--seed", "2", "--json"}));
  EXPECT_EQ(made.at("out"), data);
  EXPECT_EQ(made.at("layout"), "h5");
  EXPECT_EQ(made.at("written"), 4);
  EXPECT_EQ(made.at("complete"), true);

  const std::string predictions = (dir / "pred \"ü\" \\").string();
  const nlohmann::json split =
      parsed(smplsynth({"transfer", "--weights", transfer_fixture("small_original.zip.pt"),
                        "--from", data, "--split", "train", "--out", predictions, "--json"}));
  EXPECT_EQ(split.at("out"), predictions + "/train.h5");
  EXPECT_EQ(split.at("split"), "train");
  EXPECT_EQ(split.at("triplets"), 4);
  EXPECT_GT(split.at("pmd_mean").get<double>(), 0.0);

  const std::string obj = (dir / "o\"bj ñ").string();
  ASSERT_EQ(smplsynth({"generate", "--out", obj, "--layout", "npt-obj", "--identities", "2",
                       "--poses", "2", "--quiet"})
                .status,
            0);
  const std::string out = (dir / "a \\\"b\" ç.ply").string();
  const nlohmann::json pair = parsed(smplsynth(
      {"transfer", "--weights", transfer_fixture("small_original.zip.pt"), "--identity",
       obj + "/id0_0.obj", "--pose", obj + "/id1_1.obj", "--out", out, "--json"}));
  EXPECT_EQ(pair.at("out"), out);
  EXPECT_EQ(pair.at("vertices"), 6890);
  EXPECT_EQ(pair.at("variant"), "original");
}

}  // namespace
}  // namespace smplsynth::cli
