// Tests for smplsynth/io/torch_checkpoint.hpp on checkpoints that PyTorch 1.13 wrote in both
// formats (tests/data/transfer/, made by tools/fixtures/make_npt_fixtures.py): tensor values against the
// numpy copies numpy itself wrote, and malformed files made by editing those bytes.
#include "smplsynth/io/torch_checkpoint.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "io/zip_archive.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

namespace fs = std::filesystem;
using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;
using smplsynth::testing::write_bytes;

fs::path fixture(std::string_view name) {
  return data_path("transfer") / name;
}

std::string file_text(const fs::path& path) {
  const std::vector<std::byte> bytes = read_file_bytes(path);
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

StateDict read_text(const std::string& bytes, std::string_view where = "memory.pt") {
  return read_torch_checkpoint_bytes(std::as_bytes(std::span(bytes.data(), bytes.size())), where);
}

class BothFormats : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Torch, BothFormats, ::testing::Values("legacy", "zip"));

TEST_P(BothFormats, TensorsMatchWhatNumpyWrote) {
  // Strided, offset, shared-storage, 0-d, empty, float64 and int64 tensors: every one comes out in
  // C order with numpy's values for it.
  const StateDict dict = read_torch_checkpoint(fixture("tensors." + GetParam() + ".pt"));
  const NpzArrays expected = read_npz(fixture("tensors.npz"));
  ASSERT_EQ(dict.tensors.size(), expected.size());
  for (const auto& [key, array] : expected) {
    SCOPED_TRACE(key);
    const NdArray* got = dict.find(key);
    ASSERT_NE(got, nullptr);
    EXPECT_EQ(got->dtype, array.dtype);
    EXPECT_EQ(got->shape_string(), array.shape_string());
    EXPECT_FALSE(got->fortran_order);
    EXPECT_EQ(to_c_order<double>(*got, key), to_c_order<double>(array, key));
  }
  EXPECT_EQ(dict.find("double")->dtype, DType::kFloat64);
  EXPECT_EQ(dict.find("long")->dtype, DType::kInt64);
}

TEST_P(BothFormats, StateDictKeysInModuleOrder) {
  const StateDict dict = read_torch_checkpoint(fixture("small_original." + GetParam() + ".pt"));
  ASSERT_EQ(dict.tensors.size(), 68u);
  EXPECT_EQ(dict.tensors.front().key, "encoder.conv1.weight");
  EXPECT_EQ(dict.tensors[6].key, "decoder.conv1.weight");
  EXPECT_EQ(dict.tensors.back().key, "decoder.spadain_block3.conv_res.bias");
  EXPECT_EQ(dict.find("encoder.conv1.weight")->shape_string(), "(8,3,1)");
  EXPECT_EQ(dict.element_count(), 9117);
}

TEST(TorchCheckpoint, FormatsHoldTheSameTensors) {
  const StateDict legacy = read_torch_checkpoint(fixture("small_maxpool.legacy.pt"));
  const StateDict zip = read_torch_checkpoint(fixture("small_maxpool.zip.pt"));
  ASSERT_EQ(legacy.tensors.size(), zip.tensors.size());
  for (std::size_t i = 0; i < legacy.tensors.size(); ++i) {
    EXPECT_EQ(legacy.tensors[i].key, zip.tensors[i].key);
    EXPECT_EQ(legacy.tensors[i].array.data, zip.tensors[i].array.data);
  }
}

TEST(TorchCheckpoint, DetectsTheFormatFromTheFirstBytes) {
  const std::vector<std::byte> legacy = read_file_head(fixture("small_original.legacy.pt"), 8);
  const std::vector<std::byte> zip = read_file_head(fixture("small_original.zip.pt"), 8);
  const std::vector<std::byte> npz = read_file_head(data_path("tiny_model_py2.pkl"), 8);
  EXPECT_EQ(detect_torch_format(legacy), TorchFormat::kLegacy);
  EXPECT_EQ(detect_torch_format(zip), TorchFormat::kZip);
  EXPECT_EQ(detect_torch_format(npz), std::nullopt);
  EXPECT_EQ(detect_torch_format({}), std::nullopt);
}

TEST(TorchCheckpoint, TruncatedLegacyFilesNameTheFile) {
  const std::string bytes = file_text(fixture("small_original.legacy.pt"));
  // Inside the magic number, the state_dict pickle, the key list and the last storage.
  for (const std::size_t length :
       {std::size_t{9}, std::size_t{2000}, bytes.size() - 4000, bytes.size() - 1}) {
    SCOPED_TRACE(length);
    EXPECT_TRUE(throws_error_with([&] { read_text(bytes.substr(0, length), "cut.pt"); },
                                  {"cut.pt", length == 9 ? "magic" : "truncated"}));
  }
  EXPECT_TRUE(throws_error_with([&] { read_text(bytes + "x", "long.pt"); },
                                {"long.pt", "1 unexpected bytes after the storages"}));
}

TEST(TorchCheckpoint, TruncatedZipFilesNameTheFile) {
  ScratchDir dir;
  const std::string bytes = file_text(fixture("small_original.zip.pt"));
  write_bytes(dir / "cut.pt", bytes.substr(0, bytes.size() / 2));
  EXPECT_TRUE(
      throws_error_with([&] { read_torch_checkpoint(dir / "cut.pt"); }, {"cut.pt", "zip archive"}));
}

TEST(TorchCheckpoint, RefusesGlobalsOutsideTheAllowList) {
  // The state_dict's class, renamed to something that would run code if a Python unpickler
  // called it: the reader names the global and never calls anything.
  std::string bytes = file_text(fixture("small_original.legacy.pt"));
  const std::string from = "ccollections\nOrderedDict\n";
  const std::size_t at = bytes.find(from);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, from.size(), "cposix\nsystem\n");
  EXPECT_TRUE(throws_error_with([&] { read_text(bytes, "evil.pt"); },
                                {"evil.pt", "global 'posix.system' is not allowed"}));
}

TEST(TorchCheckpoint, RefusesOtherFiles) {
  EXPECT_TRUE(throws_error_with([] { read_text("hello, world", "text.pt"); },
                                {"text.pt", "not a PyTorch checkpoint"}));
  std::string tar(1024, '\0');
  tar.replace(257, 5, "ustar");
  EXPECT_TRUE(throws_error_with([&] { read_text(tar, "old.pt"); }, {"old.pt", "tar", "0.4"}));
  EXPECT_TRUE(throws_error_with([] { read_torch_checkpoint(data_path("tiny_model.npz")); },
                                {"tiny_model.npz", "no data.pkl"}));
  std::string bytes = file_text(fixture("small_original.legacy.pt"));
  bytes[5] ^= 1;  // inside the magic number
  EXPECT_TRUE(throws_error_with([&] { read_text(bytes, "bad.pt"); }, {"bad.pt", "magic number"}));
  EXPECT_TRUE(throws_error_with([] { read_torch_checkpoint("no/such/file.pt"); },
                                {"no/such/file.pt", "no such file"}));
}

// A copy of the zip fixture with one member replaced (or removed, or one added).
fs::path edited_zip(const ScratchDir& dir, const std::string& member, const std::string* data,
                    const std::string& added = {}) {
  detail::ZipReader source = detail::ZipReader::open_file(fixture("small_original.zip.pt"));
  std::vector<std::pair<std::string, std::vector<std::byte>>> members;
  for (std::size_t i = 0; i < source.size(); ++i) {
    std::string name = source.name(i);
    if (name.ends_with(member)) {
      if (data == nullptr) continue;
      const auto* first = reinterpret_cast<const std::byte*>(data->data());
      members.emplace_back(name, std::vector<std::byte>(first, first + data->size()));
    } else {
      members.emplace_back(name, source.read(i));
    }
  }
  if (!added.empty()) members.emplace_back(added, std::vector<std::byte>{std::byte{'.'}});
  const fs::path path = dir / "edited.pt";
  detail::ZipWriter writer(path);
  for (const auto& [name, bytes] : members)
    writer.add(name, bytes, false);
  writer.commit();
  return path;
}

TEST(TorchCheckpoint, ZipStoragesMustBeThereWithTheirSize) {
  ScratchDir dir;
  const std::string short_storage(20, '\0');  // data/0 is encoder.conv1.weight: 24 floats
  EXPECT_TRUE(
      throws_error_with([&] { read_torch_checkpoint(edited_zip(dir, "/data/0", &short_storage)); },
                        {"edited.pt", "data/0", "20 bytes, expected 96 (24 float32 elements)"}));
  EXPECT_TRUE(throws_error_with([&] { read_torch_checkpoint(edited_zip(dir, "/data/0", nullptr)); },
                                {"edited.pt", "encoder.conv1.weight", "is not in the archive"}));
  EXPECT_TRUE(throws_error_with(
      [&] { read_torch_checkpoint(edited_zip(dir, "/version", nullptr, "small/constants.pkl")); },
      {"TorchScript"}));
}

TEST(TorchCheckpoint, AStorageDeclaringAnotherSizeIsRefusedBeforeItIsInflated) {
  // 4 MB of zeros deflate to a few KB: before, all of it was inflated, then found to be wrong.
  ScratchDir dir;
  const std::string zeros(4 << 20, '\0');
  EXPECT_TRUE(throws_error_with(
      [&] { read_torch_checkpoint(edited_zip(dir, "/data/0", &zeros)); },
      {"edited.pt", "data/0", "declares 4194304 bytes, expected 96 (24 float32 elements)"}));
}

TEST(TorchCheckpoint, PolicyAllowsOnlyTorchNames) {
  const UnpicklePolicy policy = torch_pickle_policy();
  EXPECT_TRUE(policy.allow_persistent_ids);
  for (const std::string& name : policy.allowed_globals)
    EXPECT_TRUE(name.starts_with("torch.") || name == "collections.OrderedDict") << name;
}

}  // namespace
}  // namespace smplsynth::io
