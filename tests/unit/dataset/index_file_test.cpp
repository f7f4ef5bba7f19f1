// Tests for dataset.h5 against the manifest (smplsynth/dataset/index_file.hpp): reading a split
// refuses an index that maps any file but the manifest's shards of it, and verify reports one
// that is missing or maps other files or rows. The tampered indexes are written by
// write_index_file itself from an edited copy of the manifest, so that only the mapping differs.
#include "smplsynth/dataset/index_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/dataset/triplet.hpp"
#include "smplsynth/dataset/verify.hpp"
#include "support/hostile_hdf5.hpp"
#include "support/test_data.hpp"
#include "support/tiny_datasets.hpp"

namespace smplsynth::dataset {
namespace {

namespace fs = std::filesystem;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;

// A tiny dataset of three train shards in dir/data; returns the folder.
fs::path generate_three_shards(const ScratchDir& dir) {
  testing::generate_tiny(testing::tiny_plan({}), dir / "data");
  return dir / "data";
}

// Rewrites data/dataset.h5 with train shard `shard` named `file` in its mappings (the real
// manifest.json is left as it is).
void remap_shard(const fs::path& data, std::size_t shard, const std::string& file) {
  Manifest edited = read_manifest(data / kManifestName);
  edited.shards.at(shard).file = file;
  write_index_file(data, edited);
}

std::vector<std::string> verify_problems(const fs::path& data) {
  return verify_dataset(data, testing::data_path("tiny_model.npz"), {}).problems;
}

bool has_problem(const std::vector<std::string>& problems, std::string_view fragment) {
  return std::any_of(problems.begin(), problems.end(), [&](const std::string& problem) {
    return problem.find(fragment) != std::string::npos;
  });
}

TEST(IndexFile, AGeneratedIndexMapsExactlyTheManifestsShards) {
  ScratchDir dir;
  const fs::path data = generate_three_shards(dir);
  const Manifest manifest = read_manifest(data / kManifestName);
  EXPECT_EQ(index_problems(data, manifest, {"train"}), std::vector<std::string>{});
  EXPECT_EQ(verify_problems(data), std::vector<std::string>{});
}

TEST(IndexFile, AVirtualSourceOutsideTheFolderIsRefusedOnRead) {
  ScratchDir dir;
  const fs::path data = generate_three_shards(dir);
  remap_shard(data, 1, "/etc/passwd");
  EXPECT_TRUE(
      throws_error_with([&] { open_dataset_split(data, "train"); },
                        {"dataset.h5:/train/identity/",
                         "a virtual dataset mapping /etc/passwd:/identity/", "an absolute path"}));
  EXPECT_TRUE(has_problem(verify_problems(data), "a virtual dataset mapping /etc/passwd"));
  fs::create_directories(dir / "elsewhere");
  fs::copy_file(data / "train/shard-00001.h5", dir / "elsewhere/shard-00001.h5");
  remap_shard(data, 1, "../elsewhere/shard-00001.h5");
  EXPECT_TRUE(throws_error_with(
      [&] { open_dataset_split(data, "train"); },
      {"dataset.h5:/train/identity/", "../elsewhere/shard-00001.h5", "a path through '..'"}));
}

TEST(IndexFile, AnIndexMappingAnotherShardIsRefusedOnReadAndByVerify) {
  ScratchDir dir;
  const fs::path data = generate_three_shards(dir);
  // A copy of a real shard beside the others: HDF5 would read it without a word.
  fs::copy_file(data / "train/shard-00000.h5", data / "train/other.h5");
  remap_shard(data, 1, "train/other.h5");
  const std::string expected =
      "/train/identity/betas: source 1 is train/other.h5:/identity/betas rows 2..4, expected "
      "train/shard-00001.h5:/identity/betas rows 2..4 (the manifest's shard)";
  EXPECT_TRUE(throws_error_with([&] { open_dataset_split(data, "train"); },
                                {(data / "dataset.h5").string() + ": " + expected,
                                 "`smplsynth verify` lists every problem"}));
  const std::vector<std::string> problems = verify_problems(data);
  EXPECT_TRUE(has_problem(problems, "dataset.h5: " + expected))
      << ::testing::PrintToString(problems);
}

TEST(IndexFile, AnExternalLinkInTheIndexIsRefused) {
  ScratchDir dir;
  const fs::path data = generate_three_shards(dir);
  testing::put_external_link(data / "dataset.h5", "/train/identity/vertices", "/etc/passwd", "/x");
  EXPECT_TRUE(throws_error_with(
      [&] { open_dataset_split(data, "train"); },
      {"dataset.h5:/train/identity/vertices", "an external link to /etc/passwd:/x"}));
  EXPECT_TRUE(has_problem(verify_problems(data), "an external link to /etc/passwd:/x"));
}

TEST(IndexFile, AShardWithAnExternalLinkIsRefusedOnRead) {
  ScratchDir dir;
  const fs::path data = generate_three_shards(dir);
  testing::put_external_link(data / "train/shard-00002.h5", "/pose/joints", "/etc/passwd", "/x");
  // Its size changed: put the manifest's back, as a forger would.
  Manifest manifest = read_manifest(data / kManifestName);
  manifest.shards.at(2).bytes =
      static_cast<std::int64_t>(fs::file_size(data / "train/shard-00002.h5"));
  write_manifest(data / kManifestName, manifest);
  EXPECT_TRUE(
      throws_error_with([&] { open_dataset_split(data, "train"); },
                        {"shard-00002.h5:/pose/joints", "an external link to /etc/passwd:/x"}));
}

TEST(IndexFile, VerifyNamesAMissingIndex) {
  ScratchDir dir;
  const fs::path data = generate_three_shards(dir);
  fs::remove(data / "dataset.h5");
  EXPECT_TRUE(has_problem(verify_problems(data), "dataset.h5: missing"));
}

TEST(IndexFile, VerifyNamesAnIndexWithSplitsTheManifestDoesNotHave) {
  ScratchDir dir;
  const fs::path data = generate_three_shards(dir);
  Manifest edited = read_manifest(data / kManifestName);
  for (ShardRecord& shard : edited.shards)
    if (shard.file == "train/shard-00002.h5") shard.split = "extra";
  write_index_file(data, edited);
  const std::vector<std::string> problems = verify_problems(data);
  EXPECT_TRUE(
      has_problem(problems, "dataset.h5: /: holds extra, faces, train; expected faces, train"))
      << ::testing::PrintToString(problems);
  EXPECT_TRUE(has_problem(problems,
                          "/train/identity/vertices: maps 2 sources "
                          "(train/shard-00000.h5:/identity/vertices rows 0..2, "
                          "train/shard-00001.h5:/identity/vertices rows 2..4), expected "
                          "the 3 shards of split 'train' in the manifest ("))
      << ::testing::PrintToString(problems);
}

}  // namespace
}  // namespace smplsynth::dataset
