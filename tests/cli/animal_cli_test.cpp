// The animal benchmark's inputs: identities from SMAL's data file (generate --smal-data).
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "cli/run_smplsynth.hpp"
#include "cli/small_plan.hpp"
#include "smplsynth/body/smal_data.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/shard_reader.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using testing::data_path;
using testing::ScratchDir;
namespace fs = std::filesystem;

std::vector<std::string> smal_with(const fs::path& out, const fs::path& data) {
  return {"generate", "--preset", "smal", "--model", "default-animal", "--smal-data",
          data.string(), "--triplets", "4", "--out", out.string(), "--quiet"};
}

TEST(GenerateSmalData, TheIdentitiesAreTheDataFilesToysAndThePlanRecordsTheFile) {
  ScratchDir dir;
  const fs::path data = dir / "smal_CVPR2017_data.pkl";
  fs::copy_file(data_path("smal_data_py2.pkl"), data);
  run_ok(smal_with(dir / "d", data));

  // Identity i's betas are row i of toys_betas (3 betas in the fixture), in every split.
  const body::AnimalIdentities toys = body::read_smal_data(data);
  const dataset::Manifest manifest = dataset::read_manifest(dir / "d/manifest.json");
  int checked = 0;
  for (const dataset::ShardRecord& record : manifest.shards) {
    const dataset::ShardReader shard(dir / "d" / record.file);
    const io::NdArray index = shard.read(dataset::Role::kIdentity, "index", 0, shard.num_samples());
    const io::NdArray betas = shard.read(dataset::Role::kIdentity, "betas", 0, shard.num_samples());
    ASSERT_EQ(betas.shape, (std::vector<std::int64_t>{shard.num_samples(), 3}));
    const auto* id = reinterpret_cast<const std::int32_t*>(index.data.data());
    const auto* b = reinterpret_cast<const float*>(betas.data.data());
    for (std::int64_t n = 0; n < shard.num_samples(); ++n, ++checked)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(b[3 * n + k], toys.toys_betas(id[2 * n], k)) << n;
  }
  EXPECT_EQ(checked, 404);
  const nlohmann::json plan = nlohmann::json::parse(manifest.plan_json);
  EXPECT_EQ(plan.at("smal_data").at("path"), data.string());
  EXPECT_EQ(plan.at("smal_data").at("sha256"), sha256_file(data));
  run_ok({"verify", (dir / "d").string(), "--model", "default-animal", "--sample", "4"});

  // A changed file: verify names it, and --resume finds another plan.
  testing::write_bytes(data, testing::read_text(data_path("smal_data_py2.pkl")) + " ");
  EXPECT_TRUE(fails_with(
      smplsynth({"verify", (dir / "d").string(), "--model", "default-animal", "--sample", "4"}), 1,
      {data.string(), "changed since the dataset was planned"}));
  std::vector<std::string> resume = smal_with(dir / "d", data);
  resume.push_back("--resume");
  EXPECT_NE(smplsynth(resume).status, 0);
}

TEST(GenerateSmalData, RefusesAFileThatIsNotSmalsDataAndOtherPresets) {
  ScratchDir dir;
  EXPECT_TRUE(fails_with(smplsynth(smal_with(dir / "a", data_path("tiny_model_py2.pkl"))), 2,
                         {"--smal-data", "tiny_model_py2.pkl: toys_betas", "missing",
                          "v_template"}));
  EXPECT_TRUE(fails_with(smplsynth(smal_with(dir / "b", dir / "none.pkl")), 2,
                         {"--smal-data", "none.pkl"}));
  EXPECT_TRUE(fails_with(smplsynth({"generate", "--preset", "npt", "--smal-data",
                                    data_path("smal_data_py2.pkl").string(), "--out",
                                    (dir / "c").string(), "--quiet"}),
                         2, {"--smal-data", "--preset smal"}));
  EXPECT_FALSE(fs::exists(dir / "a") || fs::exists(dir / "b") || fs::exists(dir / "c"));
}

}  // namespace
}  // namespace smplsynth::cli
